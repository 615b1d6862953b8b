# visibility.embree: needs Intel Embree 3 (libembree-dev), so it is a plugin of its own, built
# only with RASTERFLOW_WITH_EMBREE and put next to the executable (bin/) so it loads by default.
if(NOT RASTERFLOW_WITH_EMBREE)
  return()
endif()
rasterflow_add_plugin(rfplugin_embree SOURCES EmbreeNode.cpp EmbreeRaycast.cpp
                      ${PROJECT_SOURCE_DIR}/nodes/Common.cpp LIBRARIES embree)
