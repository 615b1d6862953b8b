find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
list(FILTER test_sources EXCLUDE REGEX "/vtk/") # tests/vtk links VTK: its own executable
list(FILTER test_sources EXCLUDE REGEX "/mesa/") # tests/mesa links OSMesa: see bench/
list(FILTER test_sources EXCLUDE REGEX "/embree/") # tests/embree links Embree: its own executable
if(NOT RASTERFLOW_BUILD_BENCH)
  list(FILTER test_sources EXCLUDE REGEX "/bench/BenchScenesTest.cpp$") # needs rfplugin_bench
endif()
add_executable(rasterflow_tests ${test_sources} engine/FakeNodes.cpp
               ${PROJECT_SOURCE_DIR}/bench/ShrinkTriangles.cpp) # the benchmark soup's kernel
target_link_libraries(rasterflow_tests PRIVATE RasterFlow::core RasterFlow::warnings
                      GTest::gtest_main OpenMeshCore JPEG::JPEG)
target_compile_definitions(rasterflow_tests PRIVATE
  RF_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RF_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
gtest_discover_tests(rasterflow_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                     DISCOVERY_TIMEOUT 60)

# make soak (not in ctest): every graph rendered hundreds of times in one process.
add_executable(rasterflow_soak soak/Soak.cpp)
target_link_libraries(rasterflow_soak PRIVATE RasterFlow::core RasterFlow::warnings)
target_compile_definitions(rasterflow_soak PRIVATE
  RF_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RF_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
add_dependencies(rasterflow_soak rfplugin_nodes)

# Plugins the plugin tests load: kept out of bin/ so the CLI never picks them up.
foreach(plugin BadAbiPlugin NotAPlugin)
  add_library(${plugin} MODULE plugins/${plugin}.cpp)
  set_target_properties(${plugin} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY
                        ${PROJECT_BINARY_DIR}/testplugins)
  target_link_libraries(${plugin} PRIVATE RasterFlow::core)
  add_dependencies(rasterflow_tests ${plugin})
endforeach()
# A plugin loaded by name from testplugins/ (--plugin-path) by the CLI tests.
rasterflow_add_plugin(rfplugin_testfiles SOURCES plugins/FileParamPlugin.cpp)
set_target_properties(rfplugin_testfiles PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                      ${PROJECT_BINARY_DIR}/testplugins)
add_dependencies(rasterflow_tests rasterflow rfplugin_nodes rfplugin_example rfplugin_testfiles)
target_compile_definitions(rasterflow_tests PRIVATE RF_BUILD_DIR="${PROJECT_BINARY_DIR}"
  RF_PROJECT_VERSION="${PROJECT_VERSION}"
  RF_WITH_VTK=$<BOOL:${RASTERFLOW_WITH_VTK}>
  RF_WITH_MPI=$<BOOL:${RASTERFLOW_WITH_MPI}> RF_MPIEXEC="${MPIEXEC_EXECUTABLE}")

if(RASTERFLOW_WITH_VTK)
  add_subdirectory(vtk)
endif()
if(RASTERFLOW_WITH_EMBREE)
  add_subdirectory(embree)
else()
  # Without Embree the comparison cannot run: a failure under CI=true, a note elsewhere.
  add_test(NAME EmbreeAgreement.EmbreeMissing
           COMMAND sh -c "echo 'Embree 3 not found: install libembree-dev (scripts/install-deps.sh)'; test \"$CI\" != true")
endif()
add_subdirectory(sdk) # the installed tree and a plugin built outside it
if(RASTERFLOW_FUZZ)
  add_subdirectory(fuzz) # libFuzzer targets, `make fuzz`
endif()
