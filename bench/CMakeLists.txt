file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(bench_sources)
  add_executable(rasterflow_bench ${bench_sources})
  target_link_libraries(rasterflow_bench PRIVATE RasterFlow::core RasterFlow::warnings
                        benchmark::benchmark benchmark::benchmark_main)
endif()
