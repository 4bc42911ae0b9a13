find_package(nlohmann_json REQUIRED)
add_library(cli STATIC cli.cpp json.cpp)
target_include_directories(cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cli PRIVATE nlohmann_json::nlohmann_json pvr_compile_flags)

add_executable(hgpart hgpart.cpp)
target_link_libraries(hgpart PRIVATE partitioner cli pvr_compile_flags)
# `hgpart --version` and `pvr --version` print the project's VERSION.
target_compile_definitions(hgpart PRIVATE PVR_VERSION="${PROJECT_VERSION}")
install(TARGETS hgpart RUNTIME DESTINATION bin)

# pvr --error-report: every integrator against the exact reference, as a table, CSV and chart.
add_library(error_report STATIC error_report.cpp)
target_include_directories(error_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(error_report PUBLIC renderer PRIVATE pvr_compile_flags)

# The sequential scene, shared by pvr and the Python module.
add_library(serial_scene STATIC serial_scene.cpp)
target_include_directories(serial_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(serial_scene PUBLIC renderer PRIVATE pvr_compile_flags)

# pvr --serve: the viewer page built into the binary, civetweb (Debian's libcivetweb) for HTTP
# and the WebSocket, nlohmann-json for the viewer's messages. civetweb's CMake package in Debian
# names a program the library package lacks, so the library is found directly.
find_path(CIVETWEB_INCLUDE_DIR civetweb.h REQUIRED)
find_library(CIVETWEB_LIBRARY civetweb REQUIRED)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/viewer.html PVR_VIEWER_PAGE)
configure_file(viewer_page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS viewer.html)
add_library(viewer STATIC viewer_state.cpp web_server.cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cpp)
target_include_directories(viewer PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CIVETWEB_INCLUDE_DIR})
target_link_libraries(viewer PUBLIC renderer PRIVATE ${CIVETWEB_LIBRARY} nlohmann_json::nlohmann_json pvr_compile_flags)

# The renderer CLI: sequential, --simulate K, and under mpirun.
add_executable(pvr pvr.cpp simulate_command.cpp pipeline_command.cpp serve_command.cpp frame_names.cpp heap_pages.cpp)
target_link_libraries(pvr PRIVATE renderer remap parallel cli error_report serial_scene viewer pvr_compile_flags)
target_compile_definitions(pvr PRIVATE PVR_VERSION="${PROJECT_VERSION}")
install(TARGETS pvr RUNTIME DESTINATION bin)
# The chart of --error-report's CSV (matplotlib), beside pvr.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_error_report.py DESTINATION bin RENAME pvr-plot-error-report)

# Man pages from --help and --version (help2man, Debian's help2man), built with the binaries and
# installed beside them.
find_program(HELP2MAN help2man)
if(HELP2MAN)
  foreach(tool hgpart pvr)
    if(tool STREQUAL "hgpart")
      set(summary "balanced K-way hypergraph partitioning (km1 or cut), KaHyPar's command line")
    else()
      set(summary "ray-cast volume rendering of tetrahedral meshes, sequential or under mpirun")
    endif()
    add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${tool}.1
      COMMAND ${HELP2MAN} --no-info --name=${summary} --output=${CMAKE_CURRENT_BINARY_DIR}/${tool}.1 $<TARGET_FILE:${tool}>
      DEPENDS ${tool} VERBATIM)
    list(APPEND man_pages ${CMAKE_CURRENT_BINARY_DIR}/${tool}.1)
  endforeach()
  add_custom_target(man_pages ALL DEPENDS ${man_pages})
  include(GNUInstallDirs)
  install(FILES ${man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "pvr: no man pages (help2man not found; scripts/setup.sh installs it)")
endif()
