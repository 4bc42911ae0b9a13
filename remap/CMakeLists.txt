# The remap library: clusters, static distributions, screen work load, remapping hypergraph and
# the one-phase / two-phase / jagged models, simulated for K virtual processors. No MPI: the
# parallel layer calls this code unchanged.
find_library(METIS_LIB metis REQUIRED)
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)

add_library(remap
  chunks.cpp
  clusters.cpp
  cluster_data.cpp
  distribution.cpp
  screen_grid.cpp
  raster.cpp
  workload.cpp
  remap_hypergraph.cpp
  matching.cpp
  models.cpp
  bands.cpp
  metrics.cpp
  replica_window.cpp
  frame_plan.cpp
  simulate.cpp
  region_map.cpp
)
add_library(pvr::remap ALIAS remap)
target_include_directories(remap PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_include_directories(remap PRIVATE ${METIS_INCLUDE_DIR})
target_compile_features(remap PUBLIC cxx_std_20)
target_link_libraries(remap PUBLIC partitioner renderer PRIVATE ${METIS_LIB} $<BUILD_INTERFACE:pvr_compile_flags>)
