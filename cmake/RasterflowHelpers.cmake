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

# rasterflow_add_plugin(Name SOURCES a.cpp b.cpp ...): a shared library of nodes, loaded by
# the CLI with dlopen and found next to the executable.
function(rasterflow_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${name} MODULE ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
  target_link_libraries(${name} PRIVATE RasterFlow::core RasterFlow::warnings ${ARG_LIBRARIES})
endfunction()
