# A third-party plugin: one source file, one helper call. Built into build/plugins/ so it is
# loaded only when asked for (--plugin FILE or RASTERFLOW_PLUGIN_PATH).
rasterflow_add_plugin(rfplugin_example SOURCES ExamplePlugin.cpp)
set_target_properties(rfplugin_example PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)
