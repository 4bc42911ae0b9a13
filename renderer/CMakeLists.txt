# The renderer library: mesh layer (types, readers, adjacency, generators) so far. No MPI, no
# partitioner: chunks of cells come in as TetMesh / SubMesh.
find_package(ZLIB REQUIRED)

add_library(renderer
  tet_mesh.cpp
  face_adjacency.cpp
  cell_split.cpp
  reader_util.cpp
  plot3d_reader.cpp
  vtk_legacy_reader.cpp
  xml_scanner.cpp
  vtk_binary.cpp
  vtu_reader.cpp
  mesh_io.cpp
  generators.cpp
  camera.cpp
  transfer_function.cpp
  predicates.cpp
  orientation.cpp
  traversal.cpp
  integrator.cpp
  image.cpp
  recast.cpp
  render.cpp
  plot.cpp
  error_report.cpp
  visibility.cpp
)
add_library(pvr::renderer ALIAS renderer)
target_include_directories(renderer PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_features(renderer PUBLIC cxx_std_20)
target_link_libraries(renderer PRIVATE ZLIB::ZLIB $<BUILD_INTERFACE:pvr_compile_flags>)
# stb_image_write for PNG: Debian's libstb ships the compiled implementation.
target_link_libraries(renderer PRIVATE stb)
