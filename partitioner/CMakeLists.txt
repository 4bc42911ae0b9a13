# The partitioner library: no rendering concepts, no MPI, installable with a CMake package.
add_library(partitioner
  hypergraph.cpp
  hypergraph_builder.cpp
  metrics.cpp
  hmetis_io.cpp
  generators.cpp
  options.cpp
  objective.cpp
  partitioned_hypergraph.cpp
  coarsening.cpp
  initial_partitioning.cpp
  fm_refiner.cpp
  large_nets.cpp
  isolated_vertices.cpp
  multilevel.cpp
  recursive_bisection.cpp
  kway_refiner.cpp
  annealing.cpp
  kway_vcycle.cpp
  direct_kway.cpp
  kway_flows.cpp
  community_detection.cpp
  max_flow.cpp
  flow_refiner.cpp
  assignment.cpp
  refinement.cpp
  partitioner.cpp
)
add_library(pvr::partitioner ALIAS partitioner)
# libhgpartitioner.a when installed: "libpartitioner" is too generic a name for a system directory.
set_target_properties(partitioner PROPERTIES OUTPUT_NAME hgpartitioner)
target_include_directories(partitioner PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_compile_features(partitioner PUBLIC cxx_std_20)
# std::thread for Options::threads (the two halves of a bisection at once).
find_package(Threads REQUIRED)
target_link_libraries(partitioner PUBLIC Threads::Threads PRIVATE $<BUILD_INTERFACE:pvr_compile_flags>)

# cmake --install: library, headers and a package so that find_package(hgpartitioner) works.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# The public API only (and what its headers include); everything else is internal to this folder.
set(partitioner_public_headers
  partitioner.h refinement.h hypergraph.h hypergraph_builder.h types.h objective.h metrics.h hmetis_io.h
  assignment.h generators.h)
list(TRANSFORM partitioner_public_headers PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
install(FILES ${partitioner_public_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/partitioner)
install(TARGETS partitioner EXPORT hgpartitionerTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT hgpartitionerTargets NAMESPACE pvr:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hgpartitioner)
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/hgpartitionerConfig.cmake.in"
  "${CMAKE_CURRENT_BINARY_DIR}/hgpartitionerConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hgpartitioner)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/hgpartitionerConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/hgpartitionerConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/hgpartitionerConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hgpartitioner)
