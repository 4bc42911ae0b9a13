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
option(PVR_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang only; implies coverage instrumentation)" OFF)
option(PVR_HEAVY_ASSERTIONS "Enable costly from-scratch consistency checks (FM gains, pin counts)" OFF)
option(PVR_BUILD_TESTS "Build the doctest suite" ON)
option(PVR_BENCH_PEERS "Build the peer partitioners of bench/ (Zoltan PHG; bench/setup_peers.sh sets it)" OFF)
set(PVR_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Shared data (datasets, hypergraphs)")

# The instruction set. Default "auto": x86-64-v3 (AVX2, FMA; every x86 CPU since 2013-2015) when
# the compiler and the building machine both have it, the compiler's default target otherwise. The
# exact integrator is 12-16% faster with it than with plain x86-64; -march=native was no faster on
# this machine (AVX-512) and breaks valgrind. -DPVR_ARCH=native, another -march level, or empty
# (the compiler's default, for any x86-64) override it.
set(PVR_ARCH "auto" CACHE STRING "-march target: auto, empty for the compiler's default, or a -march value")
set(pvr_march "${PVR_ARCH}")
if(pvr_march STREQUAL "auto")
  set(pvr_march "")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    file(WRITE "${CMAKE_BINARY_DIR}/pvr_cpu_check.cpp"
         "int main() { return __builtin_cpu_supports(\"x86-64-v3\") ? 0 : 1; }\n")
    try_run(pvr_cpu_run pvr_cpu_compiled "${CMAKE_BINARY_DIR}/pvr_cpu_check" "${CMAKE_BINARY_DIR}/pvr_cpu_check.cpp")
    if(pvr_cpu_compiled AND pvr_cpu_run EQUAL 0)
      set(pvr_march "x86-64-v3")
    endif()
  endif()
endif()

# Warnings, target and sanitizers go through one INTERFACE target instead of global flags.
add_library(pvr_compile_flags INTERFACE)
target_compile_options(pvr_compile_flags INTERFACE -Wall -Wextra -Wpedantic)
if(pvr_march)
  include(CheckCXXCompilerFlag)
  string(MAKE_C_IDENTIFIER "PVR_HAS_MARCH_${pvr_march}" pvr_march_ok)
  check_cxx_compiler_flag("-march=${pvr_march}" ${pvr_march_ok})
  if(${pvr_march_ok})
    target_compile_options(pvr_compile_flags INTERFACE "-march=${pvr_march}")
  else()
    message(WARNING "the compiler does not accept -march=${pvr_march}; building for its default target")
    set(pvr_march "")
  endif()
endif()
message(STATUS "pvr: -march=${pvr_march} (PVR_ARCH=${PVR_ARCH})")
# No silent fused multiply-adds: g++ would contract a * b + c differently in each place an inline
# function lands, and the entry scan and the walk must compute a face's depth to the same bit
# (the exact predicates' expansion arithmetic needs separate roundings, too). Hot loops that gain
# from FMA say so explicitly (renderer/fma.h).
target_compile_options(pvr_compile_flags INTERFACE -ffp-contract=off)
if(PVR_SANITIZE)
  # Every finding ends the program: a test or a fuzz run that only printed a UBSan report would pass.
  target_compile_options(pvr_compile_flags INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(pvr_compile_flags INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(PVR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PVR_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for libFuzzer in every library; the harnesses link the fuzzer's main.
  target_compile_options(pvr_compile_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()
if(PVR_HEAVY_ASSERTIONS)
  target_compile_definitions(pvr_compile_flags INTERFACE PVR_HEAVY_ASSERTIONS=1)
endif()

add_subdirectory(partitioner)
if(EXISTS "${PROJECT_SOURCE_DIR}/renderer/CMakeLists.txt")
  add_subdirectory(renderer)
endif()
# MPI is found here so that tests/ sees MPIEXEC_EXECUTABLE; only parallel/ and apps/ link it.
# MPICH by name where it is installed: installing OpenMPI (python3-vtk9 and ParaView pull it in)
# switches the mpicxx / mpiexec alternatives to it, and the build would then mix the two.
if(NOT MPI_CXX_COMPILER AND EXISTS /usr/bin/mpicxx.mpich)
  set(MPI_CXX_COMPILER /usr/bin/mpicxx.mpich CACHE FILEPATH "MPI C++ compiler wrapper (MPICH)")
endif()
if(NOT MPIEXEC_EXECUTABLE AND EXISTS /usr/bin/mpiexec.mpich)
  set(MPIEXEC_EXECUTABLE /usr/bin/mpiexec.mpich CACHE FILEPATH "MPI launcher (MPICH)")
endif()
find_package(MPI REQUIRED COMPONENTS CXX)
message(STATUS "pvr: MPI ${MPI_CXX_VERSION} from ${MPI_CXX_COMPILER}, launched by ${MPIEXEC_EXECUTABLE}")
add_subdirectory(parallel)
if(EXISTS "${PROJECT_SOURCE_DIR}/remap/CMakeLists.txt")
  add_subdirectory(remap)
endif()
add_subdirectory(apps)
add_subdirectory(bench)

# cmake --install: find_package(pvr COMPONENTS partitioner renderer) and pkg-config files
# (pvr-renderer, hgpartitioner) that find the prefix from where they are installed.
if(TARGET renderer)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/pvrConfig.cmake.in" "${CMAKE_BINARY_DIR}/pvrConfig.cmake"
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pvr)
  write_basic_package_version_file("${CMAKE_BINARY_DIR}/pvrConfigVersion.cmake" VERSION ${PROJECT_VERSION}
    COMPATIBILITY SameMajorVersion)
  install(FILES "${CMAKE_BINARY_DIR}/pvrConfig.cmake" "${CMAKE_BINARY_DIR}/pvrConfigVersion.cmake"
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pvr)
  foreach(pc pvr-renderer hgpartitioner)
    configure_file("${PROJECT_SOURCE_DIR}/cmake/${pc}.pc.in" "${CMAKE_BINARY_DIR}/${pc}.pc" @ONLY)
    install(FILES "${CMAKE_BINARY_DIR}/${pc}.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  endforeach()
endif()
# The Python module (pybind11-dev; scripts/setup.sh installs it). Not in sanitizer or fuzz builds:
# a sanitized extension cannot be loaded by an uninstrumented python3.
option(PVR_PYTHON "Build the Python module (needs pybind11)" ON)
if(PVR_PYTHON AND NOT PVR_SANITIZE AND NOT PVR_FUZZ)
  # Debian's interpreter, whose numpy scripts/setup.sh installs, rather than one first on PATH.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the module and its test")
  endif()
  set(PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" CACHE FILEPATH "pybind11's interpreter (the same)")
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND AND Python3_FOUND)
    add_subdirectory(python)
    set(PVR_PYTHON_BUILT ON)
    message(STATUS "pvr: Python module for ${Python3_EXECUTABLE} (pybind11 ${pybind11_VERSION})")
  else()
    message(STATUS "pvr: no Python module (pybind11 or the Python headers not found; scripts/setup.sh installs them)")
  endif()
endif()

if(PVR_FUZZ)
  add_subdirectory(fuzz)
endif()

if(PVR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
