# The Python module `pvr` (pybind11): partition() and render() with numpy arrays.
pybind11_add_module(pvr_python pvr_module.cpp)
set_target_properties(pvr_python PROPERTIES OUTPUT_NAME pvr)
target_link_libraries(pvr_python PRIVATE partitioner renderer serial_scene pvr_compile_flags)
target_compile_definitions(pvr_python PRIVATE PVR_VERSION="${PROJECT_VERSION}")
# cmake --install: where Debian's python3 looks for packages under a prefix (PREFIX/lib/python3/
# dist-packages is on its path for /usr and /usr/local; other prefixes go on PYTHONPATH).
include(GNUInstallDirs)
install(TARGETS pvr_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
