# The engine: Python-free, linked alone by the C++ tests and by the extension.
add_library(gbm_core STATIC
  core/state.cpp
  core/morton.cpp
  contacts/neighbor_list.cpp
  integrate/timestep.cpp
  integrate/verlet.cpp
  integrate/fire.cpp
  forces/linear_contacts.cpp
  forces/parallel_bonds.cpp
  forces/smooth_joints.cpp
  forces/flat_joints.cpp
  forces/gather.cpp
  forces/walls.cpp
  lists/rebuild.cpp
  lists/link_rows.cpp
  links/install.cpp
  io/content_digest.cpp
  io/hdf5_file.cpp
  io/checkpoint.cpp
  io/checkpoint_v1.cpp
  simulation.cpp
  simulation_run.cpp
)
target_include_directories(gbm_core PUBLIC ${PROJECT_SOURCE_DIR}/cpp)
target_link_libraries(gbm_core PUBLIC Eigen3::Eigen HDF5::HDF5)
target_compile_features(gbm_core PUBLIC cxx_std_17)
if(GBM_OPENMP)
  target_link_libraries(gbm_core PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(gbm_core PUBLIC GBM_HAVE_OPENMP=1)
endif()
if(GBM_NATIVE_ARCH)
  target_compile_options(gbm_core PUBLIC -march=native)
endif()
# The contact loop (forces/linear_contacts.cpp) and the untracked kick (integrate/verlet.cpp)
# vectorise only where √ need not set errno and a select may compute both of its sides; neither
# changes a value (IEEE rounding is the same in a vector lane), and nothing in the engine reads
# errno or FP flags.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(forces/linear_contacts.cpp integrate/verlet.cpp PROPERTIES
    COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-fopenmp-simd")
endif()
