cmake_minimum_required(VERSION 3.18)
# C is enabled because FindHDF5 compiles a C probe.
project(gbmpp LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(cmake/GbmFlags.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)

add_subdirectory(cpp/gbm)

if(SKBUILD)
  find_package(Python REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  add_subdirectory(cpp/bindings)
endif()

option(GBM_BUILD_TESTS "Build the C++ unit tests (ctest)" ON)
if(GBM_BUILD_TESTS AND NOT SKBUILD)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
