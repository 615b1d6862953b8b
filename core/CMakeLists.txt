# Two libraries. The kernels: the math every stage calls (values, spaces, clipping,
# rasterization, visibility, shading, geometry, comparison, file formats), testable with no
# graph. The engine (core/engine): graphs, overrides, validation, planner, executor, plugins,
# on top of the kernels. A kernel compiles against an include root that holds the kernel
# folders only, so one that includes an engine header does not build.
file(GLOB_RECURSE kernel_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER kernel_sources EXCLUDE REGEX "/core/engine/")
file(GLOB engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)

set(kernel_include ${PROJECT_BINARY_DIR}/kernel-include)
file(REMOVE_RECURSE ${kernel_include})
file(MAKE_DIRECTORY ${kernel_include}/core)
file(GLOB core_entries LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(entry ${core_entries})
  get_filename_component(name ${entry} NAME)
  if(NOT name STREQUAL "engine" AND NOT name STREQUAL "CMakeLists.txt")
    file(CREATE_LINK ${entry} ${kernel_include}/core/${name} SYMBOLIC)
  endif()
endforeach()

add_library(rasterflow_kernels SHARED ${kernel_sources})
add_library(RasterFlow::kernels ALIAS rasterflow_kernels)
target_include_directories(rasterflow_kernels PRIVATE ${kernel_include}
                           INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                     $<INSTALL_INTERFACE:${RASTERFLOW_INSTALL_INCLUDEDIR}>)
target_link_libraries(rasterflow_kernels
  PUBLIC glm::glm Threads::Threads
  PRIVATE OpenMeshCore PNG::PNG PkgConfig::LIBDEFLATE JPEG::JPEG TBB::tbb RasterFlow::warnings)
target_compile_definitions(rasterflow_kernels PUBLIC GLM_FORCE_XYZW_ONLY)
target_compile_features(rasterflow_kernels PUBLIC cxx_std_20)
# The z-buffer's AVX-512 resolve (whose target implies FMA) must round each product and sum
# as its scalar and AVX2 paths do: no fused multiply-add.
set_source_files_properties(raster/ZBuffer.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

add_library(rasterflow_engine SHARED ${engine_sources})
add_library(RasterFlow::engine ALIAS rasterflow_engine)
target_include_directories(rasterflow_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:${RASTERFLOW_INSTALL_INCLUDEDIR}>)
target_link_libraries(rasterflow_engine
  PUBLIC RasterFlow::kernels nlohmann_json::nlohmann_json
  PRIVATE ${CMAKE_DL_LIBS} RasterFlow::warnings)
# Where an installed executable finds the plugins that load by default, from its own folder.
target_compile_definitions(rasterflow_engine
  PRIVATE RASTERFLOW_PLUGIN_DIR_FROM_BIN="${RASTERFLOW_PLUGINDIR_FROM_BINDIR}")

# What nodes, plugins, the CLI and the tests link: the engine and the kernels.
add_library(rasterflow_core INTERFACE)
add_library(RasterFlow::core ALIAS rasterflow_core)
target_link_libraries(rasterflow_core INTERFACE RasterFlow::engine RasterFlow::kernels)

# Installed as RasterFlow::core, ::engine and ::kernels (cmake/RasterflowInstall.cmake).
set_target_properties(rasterflow_kernels PROPERTIES EXPORT_NAME kernels INSTALL_RPATH "$ORIGIN")
set_target_properties(rasterflow_engine PROPERTIES EXPORT_NAME engine INSTALL_RPATH "$ORIGIN")
set_target_properties(rasterflow_core PROPERTIES EXPORT_NAME core)
