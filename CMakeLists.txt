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

# Warnings and sanitizers go through one INTERFACE target instead of global flags.
add_library(pvr_warnings INTERFACE)
target_compile_options(pvr_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(PVR_SANITIZE)
  target_compile_options(pvr_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(pvr_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(PVR_HEAVY_ASSERTIONS)
  target_compile_definitions(pvr_warnings INTERFACE PVR_HEAVY_ASSERTIONS=1)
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
