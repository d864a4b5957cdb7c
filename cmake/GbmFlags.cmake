# Build types and named options (DOLFINx-style Developer type; LAMMPS-style BUILD_OMP).

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Developer: optimised, every warning an error, libstdc++ assertions on. CI builds this.
set(CMAKE_CXX_FLAGS_DEVELOPER "-O2 -g -Wall -Wextra -Wpedantic -Werror -D_GLIBCXX_ASSERTIONS"
    CACHE STRING "C++ flags for the Developer build type" FORCE)
set(CMAKE_C_FLAGS_DEVELOPER "-O2 -g" CACHE STRING "C flags for the Developer build type" FORCE)
set(CMAKE_EXE_LINKER_FLAGS_DEVELOPER "" CACHE STRING "" FORCE)
set(CMAKE_SHARED_LINKER_FLAGS_DEVELOPER "" CACHE STRING "" FORCE)
set(CMAKE_MODULE_LINKER_FLAGS_DEVELOPER "" CACHE STRING "" FORCE)

find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  set(_gbm_omp_default ON)
else()
  set(_gbm_omp_default OFF)
endif()
option(GBM_OPENMP "Build the engine with OpenMP threading" ${_gbm_omp_default})

# Never on by default: a wheel built with -march=native crashes on older CPUs.
option(GBM_NATIVE_ARCH "Compile for the build machine's CPU (-march=native)" OFF)
if(GBM_NATIVE_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=native" GBM_HAS_MARCH_NATIVE)
  if(NOT GBM_HAS_MARCH_NATIVE)
    message(FATAL_ERROR "GBM_NATIVE_ARCH=ON but the compiler rejects -march=native")
  endif()
endif()
