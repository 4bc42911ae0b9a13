# The renderer library: mesh input in mesh/ (the tetrahedral mesh, its adjacency, cell splitting,
# the readers), rendering here (camera, transfer functions, the walk, integrators, images). No MPI,
# no partitioner: chunks of cells come in as TetMesh / SubMesh.
find_package(ZLIB REQUIRED)
# ParaView's colour maps are JSON (paraview_transfer.h): nlohmann-json, header only.
find_package(nlohmann_json REQUIRED)

add_library(renderer
  mesh/tet_mesh.cpp
  mesh/face_adjacency.cpp
  mesh/cell_order.cpp
  mesh/cell_data.cpp
  mesh/cell_split.cpp
  mesh/reader_util.cpp
  mesh/plot3d_reader.cpp
  mesh/vtk_legacy_reader.cpp
  mesh/xml_scanner.cpp
  mesh/vtk_binary.cpp
  mesh/vtu_reader.cpp
  mesh/mesh_io.cpp
  generators.cpp
  camera.cpp
  view_path.cpp
  transfer_function.cpp
  paraview_transfer.cpp
  predicates.cpp
  orientation.cpp
  traversal.cpp
  integrator.cpp
  image.cpp
  recast.cpp
  render.cpp
  visibility.cpp
)
add_library(pvr::renderer ALIAS renderer)
target_include_directories(renderer PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_features(renderer PUBLIC cxx_std_20)
target_link_libraries(renderer PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json $<BUILD_INTERFACE:pvr_compile_flags>)
# stb_image_write for PNG: Debian's libstb ships the compiled implementation.
target_link_libraries(renderer PRIVATE stb)
