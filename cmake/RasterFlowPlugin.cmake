# rasterflow_add_plugin(NAME SOURCES a.cpp ... [LIBRARIES lib ...]): a node plugin, the shared
# library rfplugin_NAME.so (NAME given with or without the rfplugin_ prefix), loaded by the CLI
# with dlopen: by default from its own folder and the installed plugin folder, else by name
# (--plugin NAME, "plugins": ["NAME"] in a graph) from the plugin path. The same function in
# the RasterFlow tree and, through find_package(RasterFlow), outside it.
function(rasterflow_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${name} MODULE ${ARG_SOURCES})
  if(name MATCHES "^rfplugin_")
    set(file ${name})
  else()
    set(file rfplugin_${name})
  endif()
  set_target_properties(${name} PROPERTIES PREFIX "" OUTPUT_NAME ${file} SUFFIX ".so"
                        CXX_VISIBILITY_PRESET hidden)
  target_link_libraries(${name} PRIVATE RasterFlow::core ${ARG_LIBRARIES})
  if(TARGET RasterFlow::warnings) # in the RasterFlow tree
    target_link_libraries(${name} PRIVATE RasterFlow::warnings)
  endif()
  if(DEFINED RASTERFLOW_LIBDIR_FROM_PLUGINDIR) # installed into the plugin folder
    set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/${RASTERFLOW_LIBDIR_FROM_PLUGINDIR}")
  endif()
endfunction()
