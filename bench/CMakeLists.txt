file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(bench_sources)
  add_executable(rasterflow_bench ${bench_sources})
  target_link_libraries(rasterflow_bench PRIVATE RasterFlow::core RasterFlow::warnings
                        benchmark::benchmark benchmark::benchmark_main)
endif()
if(TARGET rasterflow_bench)
  # The planner cases run whole graphs with the built-in nodes plugin.
  target_compile_definitions(rasterflow_bench PRIVATE RF_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
  add_dependencies(rasterflow_bench rfplugin_nodes)
endif()
