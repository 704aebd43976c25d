cmake_minimum_required(VERSION 3.20)
project(lmm VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LMM_NATIVE "Compile with -march=native (binaries then only run on this CPU family)" OFF)
option(LMM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LMM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (-O1 -g; UB aborts)" OFF)
option(LMM_MPI "Render across the processes of an MPI job (mpirun) where MPI is found" ON)
option(LMM_FUZZ "Build only the libFuzzer targets of tests/fuzz (clang) and the libraries they read with" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Compiler flags live on one INTERFACE target that every lmm target links.
add_library(lmm_flags INTERFACE)
target_compile_options(lmm_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter
  # GCC 12 reports false -Wrestrict positives on "literal" + std::string.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  # `#pragma omp simd` reductions vectorise hot loops without -ffast-math (no OpenMP runtime).
  -fopenmp-simd
  # errno from sqrt/pow is never read; without this GCC keeps a scalar path in vector loops.
  -fno-math-errno
  # No fused multiply-adds behind the code's back: the vector clones (core/simd.h) then round
  # exactly as the scalar code does, lane by lane.
  -ffp-contract=off
  $<$<CONFIG:Release>:-O3>
  $<$<BOOL:${LMM_NATIVE}>:-march=native>)
# Sanitized builds instrument every lmm target (the system libraries stay uninstrumented); their
# -O1 comes after any -O3 of the build type, so it is what the compiler uses.
# Undefined behaviour aborts instead of printing and going on, so that it fails the test.
set(LMM_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
if(LMM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LMM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  target_compile_options(lmm_flags INTERFACE ${LMM_SANITIZER_FLAGS} -fsanitize=fuzzer-no-link -O1 -g)
  target_link_options(lmm_flags INTERFACE ${LMM_SANITIZER_FLAGS})
elseif(LMM_SANITIZE)
  target_compile_options(lmm_flags INTERFACE ${LMM_SANITIZER_FLAGS} -O1 -g)
  target_link_options(lmm_flags INTERFACE ${LMM_SANITIZER_FLAGS})
endif()
target_include_directories(lmm_flags INTERFACE ${PROJECT_SOURCE_DIR})

find_package(TBB REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian's OpenImageIO config names /usr/include/opencv4 although OpenCV is optional at run time;
# drop include directories that do not exist instead of installing OpenCV.
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
if(_oiio_includes)
  set(_oiio_existing)
  foreach(_dir IN LISTS _oiio_includes)
    if(EXISTS "${_dir}")
      list(APPEND _oiio_existing "${_dir}")
    endif()
  endforeach()
  set_target_properties(OpenImageIO::OpenImageIO PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_oiio_existing}")
endif()
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(embree 3.13 REQUIRED)

# One-way dependencies: core <- accel <- lightmesh <- integrators <- apps.
add_subdirectory(core)
add_subdirectory(accel)
add_subdirectory(lightmesh)
# A fuzzing build is only the readers' libraries and their fuzzers.
if(LMM_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(integrators)
add_subdirectory(apps)

if(LMM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
