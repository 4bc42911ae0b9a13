# Tools behind the benchmarks and the figures in docs/, never installed:
#   remap_simulate: the experiment driver of the remap (JSON lines): what pvr --simulate runs, with
#     the knobs a user does not need (weighting schemes, partitioner settings, warm starts);
#     bench/reproduce_thesis.py runs it.
#   recast_vs_bruteforce: the renderer against every-cell brute force on one view.
#   refine_mesh: refined copies of the shared meshes for bench/big_mesh_bench.py.
if(TARGET remap)
  add_executable(remap_simulate remap_simulate.cpp)
  target_link_libraries(remap_simulate PRIVATE remap pvr_compile_flags)
  target_compile_definitions(remap_simulate PRIVATE PVR_SHARED_DIR="${PVR_SHARED_DIR}")
endif()
if(TARGET renderer)
  add_executable(recast_vs_bruteforce recast_vs_bruteforce.cpp)
  target_link_libraries(recast_vs_bruteforce PRIVATE renderer pvr_compile_flags)
  add_executable(refine_mesh refine_mesh.cpp)
  target_link_libraries(refine_mesh PRIVATE renderer pvr_compile_flags)
endif()

if(NOT PVR_BENCH_PEERS)
  return()
endif()
# Peer partitioners for bench/hypergraph_suite.py, configured only with -DPVR_BENCH_PEERS=ON
# (bench/setup_peers.sh installs what they need and sets it). Nothing here is needed to build or
# test pvr: a peer whose library is missing is skipped with a warning, never an error.
#
# zoltan_phg: Debian's libtrilinos-zoltan-dev. That Zoltan is built on Open MPI, while the project
# uses MPICH, so the driver is compiled against Open MPI's mpi.h (from libopenmpi-dev, or unpacked
# from its package into PVR_PEERS_DIR by setup_peers.sh without installing it, which would switch
# the machine's mpicc/mpiexec alternatives) and links Open MPI's libmpi.so.40 by name.
set(PVR_PEERS_DIR "${CMAKE_BINARY_DIR}/peers" CACHE PATH "Where bench/setup_peers.sh unpacks peer headers")
find_path(ZOLTAN_INCLUDE_DIR zoltan.h PATH_SUFFIXES trilinos)
find_library(ZOLTAN_LIBRARY NAMES trilinos_zoltan zoltan)
find_path(ZOLTAN_MPI_INCLUDE_DIR mpi.h NO_DEFAULT_PATH
  PATHS "${PVR_PEERS_DIR}/usr/lib/x86_64-linux-gnu/openmpi/include" /usr/lib/x86_64-linux-gnu/openmpi/include)
find_file(ZOLTAN_MPI_LIBRARY libmpi.so.40 PATHS /usr/lib/x86_64-linux-gnu /usr/lib/x86_64-linux-gnu/openmpi/lib NO_DEFAULT_PATH)
foreach(what ZOLTAN_INCLUDE_DIR ZOLTAN_LIBRARY ZOLTAN_MPI_INCLUDE_DIR ZOLTAN_MPI_LIBRARY)
  if(NOT ${what})
    message(WARNING "bench: ${what} not found, zoltan_phg not built (run bench/setup_peers.sh)")
    return()
  endif()
endforeach()
message(STATUS "bench: zoltan_phg with ${ZOLTAN_LIBRARY} on ${ZOLTAN_MPI_LIBRARY}")

add_executable(zoltan_phg zoltan_phg.cpp)
target_include_directories(zoltan_phg SYSTEM PRIVATE ${ZOLTAN_MPI_INCLUDE_DIR} ${ZOLTAN_INCLUDE_DIR})
target_link_libraries(zoltan_phg PRIVATE partitioner ${ZOLTAN_LIBRARY} ${ZOLTAN_MPI_LIBRARY} pvr_compile_flags)
# The C API only: Open MPI's deprecated C++ bindings would need libmpi_cxx.
target_compile_definitions(zoltan_phg PRIVATE OMPI_SKIP_MPICXX=1)
