# cmake --install BUILD --prefix P: the CLI in P/bin, the built-in plugins in the plugin folder
# it loads by default, the libraries and headers a plugin builds against, and
# RasterFlowConfig.cmake so that a plugin outside the tree can find_package(RasterFlow)
# (folders: RasterflowInstallDirs.cmake).
include(CMakePackageConfigHelpers)
# Not in the build folder's top: find_package with the build folder as a prefix must not take
# the installed tree's config for its own.
set(rf_config_dir ${PROJECT_BINARY_DIR}/install-config)

set_target_properties(rasterflow PROPERTIES INSTALL_RPATH "$ORIGIN/${RASTERFLOW_LIBDIR_FROM_BINDIR}")
install(TARGETS rasterflow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(rf_default_plugins rfplugin_nodes)
if(TARGET rfplugin_vtk)
  list(APPEND rf_default_plugins rfplugin_vtk)
endif()
if(TARGET rfplugin_embree)
  list(APPEND rf_default_plugins rfplugin_embree)
endif()
install(TARGETS ${rf_default_plugins} LIBRARY DESTINATION ${RASTERFLOW_INSTALL_PLUGINDIR})

install(TARGETS rasterflow_kernels rasterflow_engine rasterflow_core EXPORT RasterFlowTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/ DESTINATION ${RASTERFLOW_INSTALL_INCLUDEDIR}/core
        FILES_MATCHING PATTERN "*.h")
install(EXPORT RasterFlowTargets NAMESPACE RasterFlow:: DESTINATION ${RASTERFLOW_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/RasterFlowConfig.cmake.in
  ${rf_config_dir}/RasterFlowConfig.cmake
  INSTALL_DESTINATION ${RASTERFLOW_INSTALL_CMAKEDIR}
  PATH_VARS RASTERFLOW_INSTALL_PLUGINDIR CMAKE_INSTALL_BINDIR)
# Before 1.0 a minor version may change the plugin ABI: a plugin asks for 0.1, gets 0.1.x.
write_basic_package_version_file(${rf_config_dir}/RasterFlowConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${rf_config_dir}/RasterFlowConfig.cmake
              ${rf_config_dir}/RasterFlowConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/RasterFlowPlugin.cmake
        DESTINATION ${RASTERFLOW_INSTALL_CMAKEDIR})
