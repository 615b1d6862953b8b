# A third-party plugin: one source file, one helper call. Built in the RasterFlow tree (through
# plugins/CMakeLists.txt) or on its own against an installed RasterFlow:
#   cmake -S plugins/example -B build-example -DCMAKE_PREFIX_PATH=/opt/rasterflow
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.20)
  project(rfplugin_example LANGUAGES CXX)
  find_package(RasterFlow 0.1 REQUIRED)
endif()
rasterflow_add_plugin(rfplugin_example SOURCES ExamplePlugin.cpp)
