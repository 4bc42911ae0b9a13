# libFuzzer harnesses, one per input format (-DPVR_FUZZ=ON with clang; scripts/fuzz.sh runs them).
# Seed corpora come from tests/data and the shared samples (fuzz/seeds.sh), dictionaries from
# fuzz/dict/.
set(pvr_fuzz_harnesses
  fuzz_hgr:partitioner
  fuzz_part_files:partitioner
  fuzz_vtk_legacy:renderer
  fuzz_vtu:renderer
  fuzz_plot3d:renderer
  fuzz_transfer_function:renderer
  fuzz_paraview_colormap:renderer
  fuzz_camera:renderer
  fuzz_viewer_message:viewer
  fuzz_cli:cli)
foreach(entry ${pvr_fuzz_harnesses})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 library)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${library} pvr_compile_flags)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
