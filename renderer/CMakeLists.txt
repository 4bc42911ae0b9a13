# The renderer library: mesh input in mesh/ (the tetrahedral mesh, its adjacency, cell splitting,
# the readers), rendering here (camera, transfer functions, the walk, integrators, images). No MPI,
# no partitioner: chunks of cells come in as TetMesh / SubMesh.
find_package(ZLIB REQUIRED)
# VTK XML's two other compressors (vtkLZMADataCompressor, vtkLZ4DataCompressor). Debian's liblz4
# has no CMake package: the library and header are found directly.
find_package(LibLZMA REQUIRED)
find_library(LZ4_LIBRARY NAMES lz4 REQUIRED)
find_path(LZ4_INCLUDE_DIR lz4.h REQUIRED)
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
  mesh/pvtu_reader.cpp
  mesh/vtk_binary.cpp
  mesh/vtu_reader.cpp
  mesh/mesh_io.cpp
  generators.cpp
  camera.cpp
  view_path.cpp
  transfer_function.cpp
  paraview_transfer.cpp
  paraview_camera.cpp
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
target_include_directories(renderer PRIVATE ${LZ4_INCLUDE_DIR})
target_link_libraries(renderer PRIVATE ZLIB::ZLIB LibLZMA::LibLZMA ${LZ4_LIBRARY} nlohmann_json::nlohmann_json $<BUILD_INTERFACE:pvr_compile_flags>)
# stb_image_write for PNG: Debian's libstb ships the compiled implementation.
target_link_libraries(renderer PRIVATE stb)
