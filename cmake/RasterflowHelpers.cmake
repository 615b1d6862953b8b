# Warnings for every RasterFlow target; errors when CI=true.
add_library(rasterflow_warnings INTERFACE)
add_library(RasterFlow::warnings ALIAS rasterflow_warnings)
target_compile_options(rasterflow_warnings INTERFACE -Wall -Wextra -Wshadow -Wpedantic)
# GCC 12 reports false -Wrestrict / -Wmaybe-uninitialized inside libstdc++'s std::string at -O2
# (GCC bugs 105329, 105651); they point at no line of ours.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(rasterflow_warnings INTERFACE -Wno-restrict -Wno-maybe-uninitialized)
endif()
if("$ENV{CI}" STREQUAL "true")
  target_compile_options(rasterflow_warnings INTERFACE -Werror)
endif()

# rasterflow_add_plugin(Name SOURCES a.cpp b.cpp ... [LIBRARIES ...]), also installed for
# plugins built outside the tree.
include(${CMAKE_CURRENT_LIST_DIR}/RasterFlowPlugin.cmake)
