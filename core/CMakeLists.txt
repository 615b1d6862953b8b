file(GLOB_RECURSE core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rasterflow_core SHARED ${core_sources})
add_library(RasterFlow::core ALIAS rasterflow_core)
target_include_directories(rasterflow_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rasterflow_core
  PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE OpenMeshCore PNG::PNG TBB::tbb ${CMAKE_DL_LIBS} RasterFlow::warnings)
target_compile_definitions(rasterflow_core PUBLIC GLM_FORCE_XYZW_ONLY)
