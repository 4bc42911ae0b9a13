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
  mesh/vtu_writer.cpp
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
  output_file.cpp
  image.cpp
  recast.cpp
  render.cpp
  visibility.cpp
  stb_image_write_impl.cpp
)
set_source_files_properties(stb_image_write_impl.cpp PROPERTIES COMPILE_OPTIONS "-w;-fno-sanitize=all")
add_library(pvr::renderer ALIAS renderer)
target_include_directories(renderer PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_features(renderer PUBLIC cxx_std_20)
target_include_directories(renderer PRIVATE ${LZ4_INCLUDE_DIR})
# nlohmann-json is header only: nothing to link, so an installed renderer does not ask for it.
target_link_libraries(renderer PRIVATE ZLIB::ZLIB LibLZMA::LibLZMA ${LZ4_LIBRARY}
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:pvr_compile_flags>)
set_target_properties(renderer PROPERTIES OUTPUT_NAME pvr_renderer)

# cmake --install: the library, the headers of its public API (and those they include) and the
# pvr package's renderer component (cmake/pvrConfig.cmake.in: find_package(pvr COMPONENTS renderer)).
include(GNUInstallDirs)
set(renderer_public_headers
  render.h camera.h transfer_function.h paraview_transfer.h paraview_camera.h image.h generators.h
  integrator.h view_path.h visibility.h traversal.h predicates.h exact_series.h fma.h vec3.h
  mesh/mesh_io.h mesh/vtu_writer.h output_file.h mesh/tet_mesh.h mesh/cell_order.h mesh/cell_data.h mesh/cell_split.h
  mesh/face_adjacency.h mesh/mesh_error.h)
foreach(header ${renderer_public_headers})
  get_filename_component(subdir ${header} DIRECTORY)
  install(FILES ${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/renderer/${subdir})
endforeach()
target_include_directories(renderer PUBLIC $<INSTALL_INTERFACE:include>)
install(TARGETS renderer EXPORT pvrRendererTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT pvrRendererTargets NAMESPACE pvr:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pvr)
