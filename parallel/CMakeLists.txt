# The MPI layer: the only place (with apps/) that knows about MPI. Partitioner, renderer and
# remap stay MPI-free.
add_library(parallel
  mpi_session.cpp
  image_exchange.cpp
  chunk_exchange.cpp
  cluster_packet.cpp
  local_volume.cpp
  pixel_sharing.cpp
  remap_pipeline.cpp
  remap_pipeline_setup.cpp
)
target_include_directories(parallel PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parallel PUBLIC renderer remap MPI::MPI_CXX PRIVATE pvr_compile_flags)
