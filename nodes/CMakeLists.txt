file(GLOB_RECURSE node_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
rasterflow_add_plugin(rfplugin_nodes SOURCES ${node_sources})
