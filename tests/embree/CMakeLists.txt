# Tests that need Embree: visibility.embree against visibility.raycast. Built only with
# RASTERFLOW_WITH_EMBREE (tests/CMakeLists.txt adds a failing-under-CI note without it).
add_executable(rasterflow_embree_tests EmbreeAgreementTest.cpp
               ${PROJECT_SOURCE_DIR}/plugins/embree/EmbreeRaycast.cpp)
target_link_libraries(rasterflow_embree_tests PRIVATE RasterFlow::core RasterFlow::warnings
                      GTest::gtest_main embree)
target_compile_definitions(rasterflow_embree_tests PRIVATE RF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RF_BIN_DIR="${PROJECT_BINARY_DIR}/bin" RF_BUILD_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(rasterflow_embree_tests rasterflow rfplugin_nodes rfplugin_embree)
gtest_discover_tests(rasterflow_embree_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                     DISCOVERY_TIMEOUT 60)
