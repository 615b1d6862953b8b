add_subdirectory(example)
# The example is loaded only when asked for (--plugin, "plugins" in a graph): built into
# build/plugins/, not next to the executable, and not installed.
set_target_properties(rfplugin_example PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)
add_subdirectory(vtk)
add_subdirectory(embree)
