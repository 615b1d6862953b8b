# rfplugin_bench: the nodes the benchmark scenes (bench/scenes) need beyond the built-in ones;
# next to the executable, so `rasterflow run bench/scenes/*.json` loads it by default.
rasterflow_add_plugin(rfplugin_bench SOURCES BenchPlugin.cpp ShrinkTriangles.cpp)

# rasterflow_bench: the Google Benchmark cases (every other .cpp here).
find_package(benchmark)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER bench_sources EXCLUDE REGEX "/(BenchPlugin|ShrinkTriangles|MesaPeer)\\.cpp$")
if(bench_sources AND benchmark_FOUND)
  add_executable(rasterflow_bench ${bench_sources})
  target_link_libraries(rasterflow_bench PRIVATE RasterFlow::core RasterFlow::warnings
                        benchmark::benchmark benchmark::benchmark_main)
  # The planner cases run whole graphs with the built-in nodes plugin.
  target_compile_definitions(rasterflow_bench PRIVATE RF_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
  add_dependencies(rasterflow_bench rfplugin_nodes)
endif()

# rasterflow_bench_mesa (make bench-mesa): the scenes through RasterFlow and through Mesa's
# fixed-function GL in OSMesa; built only when pkg-config finds osmesa (libosmesa6-dev).
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
endif()
if(OSMESA_FOUND)
  add_executable(rasterflow_bench_mesa MesaPeer.cpp)
  target_link_libraries(rasterflow_bench_mesa PRIVATE RasterFlow::core RasterFlow::warnings
                        PkgConfig::OSMESA)
  target_compile_definitions(rasterflow_bench_mesa PRIVATE RF_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                             RF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(rasterflow_bench_mesa rfplugin_nodes rfplugin_bench)
else()
  message(STATUS "OSMesa not found (pkg-config osmesa): rasterflow_bench_mesa is not built")
endif()

# The test suite checks that the scenes validate, with this plugin loaded.
if(TARGET rasterflow_tests)
  add_dependencies(rasterflow_tests rfplugin_bench)
endif()
