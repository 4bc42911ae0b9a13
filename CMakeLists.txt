cmake_minimum_required(VERSION 3.20)
project(pvr VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: every benchmark figure in the README is a Release figure.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(PVR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PVR_HEAVY_ASSERTIONS "Enable costly from-scratch consistency checks (FM gains, pin counts)" OFF)
option(PVR_BUILD_TESTS "Build the doctest suite" ON)
set(PVR_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Shared data (datasets, hypergraphs)")

# The instruction set. The setup script builds on the machine that runs the binary, so the default
# is that machine's own (-march=native: FMA, AVX2; the exact integrator is 6-12% faster than with
# plain x86-64). A cluster whose nodes differ from the build host wants -DPVR_ARCH=x86-64-v3 or
# another level every node has; -DPVR_ARCH= (empty) builds for any x86-64.
set(PVR_ARCH "native" CACHE STRING "Target for -march (empty: the compiler's default)")

# Warnings, target and sanitizers go through one INTERFACE target instead of global flags.
add_library(pvr_compile_flags INTERFACE)
target_compile_options(pvr_compile_flags INTERFACE -Wall -Wextra -Wpedantic)
if(PVR_ARCH)
  include(CheckCXXCompilerFlag)
  string(MAKE_C_IDENTIFIER "PVR_HAS_MARCH_${PVR_ARCH}" pvr_march_ok)
  check_cxx_compiler_flag("-march=${PVR_ARCH}" ${pvr_march_ok})
  if(${pvr_march_ok})
    target_compile_options(pvr_compile_flags INTERFACE "-march=${PVR_ARCH}")
  else()
    message(WARNING "the compiler does not accept -march=${PVR_ARCH}; building for its default target")
  endif()
endif()
# No silent fused multiply-adds: g++ would contract a * b + c differently in each place an inline
# function lands, and the entry scan and the walk must compute a face's depth to the same bit
# (the exact predicates' expansion arithmetic needs separate roundings, too). Hot loops that gain
# from FMA say so explicitly (renderer/fma.h).
target_compile_options(pvr_compile_flags INTERFACE -ffp-contract=off)
if(PVR_SANITIZE)
  target_compile_options(pvr_compile_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(pvr_compile_flags INTERFACE -fsanitize=address,undefined)
endif()
if(PVR_HEAVY_ASSERTIONS)
  target_compile_definitions(pvr_compile_flags INTERFACE PVR_HEAVY_ASSERTIONS=1)
endif()

add_subdirectory(partitioner)
if(EXISTS "${PROJECT_SOURCE_DIR}/renderer/CMakeLists.txt")
  add_subdirectory(renderer)
endif()
# MPI is found here so that tests/ sees MPIEXEC_EXECUTABLE; only parallel/ and apps/ link it.
find_package(MPI REQUIRED COMPONENTS CXX)
add_subdirectory(parallel)
if(EXISTS "${PROJECT_SOURCE_DIR}/remap/CMakeLists.txt")
  add_subdirectory(remap)
endif()
add_subdirectory(apps)

if(PVR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
