find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(gbm_tests
  test_linear.cpp
  test_neighbor_list.cpp
  test_dynamics.cpp
  test_timestep.cpp
  test_parallel_bond.cpp
  test_bonded_dynamics.cpp
  test_smooth_joint.cpp
  test_flat_joint.cpp
  test_io.cpp
  test_checkpoint.cpp
  test_no_allocation.cpp
  test_fire.cpp
  test_contact_loop.cpp
  test_integrate.cpp
  test_force_threads.cpp
)
target_link_libraries(gbm_tests PRIVATE gbm_core GTest::gtest GTest::gtest_main)
gtest_discover_tests(gbm_tests DISCOVERY_TIMEOUT 60)
