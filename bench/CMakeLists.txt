# rfplugin_bench: the nodes the benchmark scenes (bench/scenes) need beyond the built-in ones;
# next to the executable, so `rasterflow run bench/scenes/*.json` loads it by default.
rasterflow_add_plugin(rfplugin_bench SOURCES BenchPlugin.cpp ShrinkTriangles.cpp)

# rasterflow_bench: the Google Benchmark cases (every other .cpp here).
find_package(benchmark)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER bench_sources EXCLUDE REGEX "/(BenchPlugin|ShrinkTriangles|MesaPeer|GlPeer|CompositeBench)\\.cpp$")
if(bench_sources AND benchmark_FOUND)
  add_executable(rasterflow_bench ${bench_sources})
  target_link_libraries(rasterflow_bench PRIVATE RasterFlow::core RasterFlow::warnings
                        benchmark::benchmark benchmark::benchmark_main)
  # The planner cases run whole graphs with the built-in nodes plugin.
  target_compile_definitions(rasterflow_bench PRIVATE RF_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
  add_dependencies(rasterflow_bench rfplugin_nodes)
  # RaycastBench.cpp times visibility.embree's kernel beside the textbook ray caster.
  if(RASTERFLOW_WITH_EMBREE)
    target_sources(rasterflow_bench PRIVATE ${PROJECT_SOURCE_DIR}/plugins/embree/EmbreeRaycast.cpp)
    target_link_libraries(rasterflow_bench PRIVATE embree)
    target_compile_definitions(rasterflow_bench PRIVATE RF_WITH_EMBREE=1)
  endif()
endif()

# rasterflow_bench_composite (make bench-composite, under mpirun): the sort-last composite's time
# and bytes per rank against the cost model.
if(RASTERFLOW_WITH_MPI)
  add_executable(rasterflow_bench_composite CompositeBench.cpp
                 ${PROJECT_SOURCE_DIR}/apps/MpiComposite.cpp)
  target_link_libraries(rasterflow_bench_composite PRIVATE RasterFlow::core RasterFlow::warnings
                        MPI::MPI_C)
  # The C API only: mpi.h would otherwise pull in OpenMPI's deprecated C++ bindings.
  target_compile_definitions(rasterflow_bench_composite PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()

# rasterflow_bench_mesa (make bench-mesa): the scenes through RasterFlow and through Mesa's
# fixed-function GL in OSMesa; built only when pkg-config finds osmesa (libosmesa6-dev).
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
endif()
if(OSMESA_FOUND)
  add_executable(rasterflow_bench_mesa MesaPeer.cpp GlPeer.cpp)
  target_link_libraries(rasterflow_bench_mesa PRIVATE RasterFlow::core RasterFlow::warnings
                        PkgConfig::OSMESA)
  target_compile_definitions(rasterflow_bench_mesa PRIVATE RF_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                             RF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(rasterflow_bench_mesa rfplugin_nodes rfplugin_bench)
endif()

# rasterflow_mesa_tests (tests/mesa): Mesa's GL as a second opinion on the pictures. Not in
# sanitizer builds (LLVM's JIT inside llvmpipe is not built for them).
if(TARGET rasterflow_tests AND NOT RASTERFLOW_SANITIZE)
  if(OSMESA_FOUND)
    find_package(GTest REQUIRED)
    include(GoogleTest)
    add_executable(rasterflow_mesa_tests ${PROJECT_SOURCE_DIR}/tests/mesa/MesaAgreementTest.cpp
                   GlPeer.cpp)
    target_link_libraries(rasterflow_mesa_tests PRIVATE RasterFlow::core RasterFlow::warnings
                          PkgConfig::OSMESA GTest::gtest_main)
    target_compile_definitions(rasterflow_mesa_tests PRIVATE
      RF_BIN_DIR="${PROJECT_BINARY_DIR}/bin" RF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(rasterflow_mesa_tests rfplugin_nodes rfplugin_bench)
    gtest_discover_tests(rasterflow_mesa_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         DISCOVERY_TIMEOUT 60)
  else()
    # Without OSMesa the comparison cannot run: a failure under CI=true, a note elsewhere.
    add_test(NAME MesaAgreement.OSMesaMissing
             COMMAND sh -c "echo 'OSMesa not found: install libosmesa6-dev (scripts/install-deps.sh)'; test \"$CI\" != true")
  endif()
endif()
if(NOT OSMESA_FOUND)
  message(STATUS "OSMesa not found (pkg-config osmesa): rasterflow_bench_mesa is not built")
endif()

# The test suite checks that the scenes validate, with this plugin loaded.
if(TARGET rasterflow_tests)
  add_dependencies(rasterflow_tests rfplugin_bench)
endif()
