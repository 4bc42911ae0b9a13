find_package(doctest REQUIRED)
include(doctest)

# One doctest binary per library, so that each area builds and tests on its own.
# Data paths come from compile definitions, never from the working directory.
add_executable(partitioner_tests
  main.cpp
  hypergraph_test.cpp
  hmetis_io_test.cpp
  metrics_test.cpp
  partitioner_test.cpp
  objective_test.cpp
  annealing_test.cpp
  refinement_test.cpp
)
target_link_libraries(partitioner_tests PRIVATE partitioner doctest::doctest pvr_compile_flags)
target_compile_definitions(partitioner_tests PRIVATE
  PVR_SHARED_DIR="${PVR_SHARED_DIR}"
  PVR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
doctest_discover_tests(partitioner_tests)

# End-to-end tests of the hgpart CLI (exit codes, messages, JSON) as a shell script.
add_test(NAME hgpart_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hgpart_cli_test.sh
  $<TARGET_FILE:hgpart> ${PVR_SHARED_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/data)

# The hypergraph suite's scripts (bench/generate_hypergraphs.py, hypergraph_check.py,
# hypergraph_suite.py) on tiny generated instances, so that they cannot rot.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME bench_scripts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_scripts_test.sh ${Python3_EXECUTABLE}
    $<TARGET_FILE:hgpart> $<TARGET_FILE:pvr> ${PVR_SHARED_DIR})
  set_tests_properties(bench_scripts PROPERTIES TIMEOUT 120)
endif()

# The Python module (python/), with Debian's interpreter and numpy.
if(PVR_PYTHON_BUILT)
  add_test(NAME python_module COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_module_test.py
    $<TARGET_FILE_DIR:pvr_python> $<TARGET_FILE:pvr>)
  set_tests_properties(python_module PROPERTIES ENVIRONMENT "PVR_SHARED_DIR=${PVR_SHARED_DIR}" TIMEOUT 120)
endif()

# Renderer mesh layer: readers, face adjacency, cell splits, generators.
if(TARGET renderer)
find_package(ZLIB REQUIRED)
find_package(LibLZMA REQUIRED)
add_executable(renderer_tests
  main.cpp
  renderer_mesh_test.cpp
  renderer_cell_split_test.cpp
  renderer_plot3d_test.cpp
  renderer_vtk_legacy_test.cpp
  renderer_vtu_test.cpp
  renderer_real_data_test.cpp
  renderer_render_test.cpp
  renderer_error_report_test.cpp
  renderer_stability_test.cpp
  renderer_adaptive_test.cpp
  renderer_recast_test.cpp
  renderer_view_path_test.cpp
  renderer_paraview_test.cpp
  renderer_vtk_parts_test.cpp
  renderer_visibility_test.cpp
  renderer_camera_test.cpp
  viewer_state_test.cpp
)
target_link_libraries(renderer_tests PRIVATE renderer error_report viewer ZLIB::ZLIB LibLZMA::LibLZMA ${LZ4_LIBRARY} doctest::doctest pvr_compile_flags)
target_include_directories(renderer_tests PRIVATE ${LZ4_INCLUDE_DIR})
target_compile_definitions(renderer_tests PRIVATE
  PVR_SHARED_DIR="${PVR_SHARED_DIR}"
  PVR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
doctest_discover_tests(renderer_tests)
endif()

# cmake --install gives a usable CMake package (library, headers, config files). Not under
# PVR_SANITIZE: the installed library is then instrumented and a plain consumer cannot link it.
if(NOT PVR_SANITIZE)
  add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
    ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
endif()

# The partitioner's experiment driver: every hgp::Options knob on an hMETIS file;
# bench/seed_spread.py runs it. Not a test.
add_executable(partitioner_knobs partitioner_knobs.cpp)
target_link_libraries(partitioner_knobs PRIVATE partitioner pvr_compile_flags)

# Remap layer: clusters, work load, remapping hypergraph, models, simulation.
if(TARGET remap)
add_executable(remap_tests
  main.cpp
  clusters_test.cpp
  workload_test.cpp
  models_test.cpp
  frame_plan_test.cpp
  simulate_test.cpp
)
target_link_libraries(remap_tests PRIVATE remap doctest::doctest pvr_compile_flags)
target_compile_definitions(remap_tests PRIVATE
  PVR_SHARED_DIR="${PVR_SHARED_DIR}"
  PVR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
doctest_discover_tests(remap_tests)
endif()

# MPI layer, run under mpiexec with several rank counts (oversubscribing the two cores is fine).
if(TARGET parallel)
add_executable(mpi_tests mpi_main.cpp mpi_render_test.cpp mpi_pipeline_test.cpp mpi_chunk_read_test.cpp
  mpi_sharing_test.cpp)
target_link_libraries(mpi_tests PRIVATE parallel renderer doctest::doctest pvr_compile_flags)
target_compile_definitions(mpi_tests PRIVATE PVR_SHARED_DIR="${PVR_SHARED_DIR}"
  PVR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
foreach(ranks 1 2 3 4)
  add_test(NAME mpi_render_np${ranks} COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks}
    $<TARGET_FILE:mpi_tests>)
  set_tests_properties(mpi_render_np${ranks} PROPERTIES TIMEOUT 120)
endforeach()
add_executable(mpi_abort_probe mpi_abort_probe.cpp)
target_link_libraries(mpi_abort_probe PRIVATE parallel pvr_compile_flags)
add_test(NAME mpi_failure_aborts_all_ranks COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_abort_test.sh
  ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:mpi_abort_probe>)
set_tests_properties(mpi_failure_aborts_all_ranks PROPERTIES TIMEOUT 90)
endif()

# The inputs fuzzing found: clean one-line errors within the memory bound.
if(Python3_EXECUTABLE)
  add_test(NAME reader_regressions COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regressions_test.sh
    $<TARGET_FILE:pvr> $<TARGET_FILE:hgpart> ${Python3_EXECUTABLE})
  set_tests_properties(reader_regressions PROPERTIES TIMEOUT 300)
endif()

# The chart of --error-report's CSV (scripts/plot_error_report.py, matplotlib; skipped without it).
if(Python3_EXECUTABLE)
  add_test(NAME plot_error_report COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/plot_error_report_test.py
    $<TARGET_FILE:pvr>)
  set_tests_properties(plot_error_report PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()

# pvr --serve: the protocol without a browser (robustness, figures equal --json's), then the
# viewer page in headless Chromium (skipped, exit 77, where Chromium or Selenium is absent).
if(Python3_EXECUTABLE)
  add_test(NAME serve_protocol COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/serve_protocol_test.py
    --pvr $<TARGET_FILE:pvr> --mpiexec ${MPIEXEC_EXECUTABLE})
  add_test(NAME serve_browser COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/serve_browser_test.py
    --pvr $<TARGET_FILE:pvr> --mpiexec ${MPIEXEC_EXECUTABLE})
  set_tests_properties(serve_protocol serve_browser PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()

# pvr end to end: mpiexec images equal the sequential image, failures end all ranks, --simulate.
add_test(NAME pvr_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pvr_cli_test.sh $<TARGET_FILE:pvr> ${MPIEXEC_EXECUTABLE})
set_tests_properties(pvr_cli PROPERTIES TIMEOUT 400 ENVIRONMENT "PVR_SHARED_DIR=${PVR_SHARED_DIR}")
