# The folders of an installed tree (relative to the prefix) and the relative paths between them,
# so an installed tree can be moved as a whole:
#   bin/rasterflow                     finds its libraries through RPATH $ORIGIN/../lib
#   lib/librasterflow_*.so
#   lib/rasterflow/plugins/rfplugin_*  the plugins that load by default, found from bin/
#   include/rasterflow/core/...        the headers a plugin includes
#   lib/cmake/RasterFlow/              RasterFlowConfig.cmake, for find_package(RasterFlow)
include(GNUInstallDirs)
set(RASTERFLOW_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/rasterflow)
set(RASTERFLOW_INSTALL_PLUGINDIR ${CMAKE_INSTALL_LIBDIR}/rasterflow/plugins)
set(RASTERFLOW_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/RasterFlow)

file(RELATIVE_PATH RASTERFLOW_LIBDIR_FROM_BINDIR /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
file(RELATIVE_PATH RASTERFLOW_LIBDIR_FROM_PLUGINDIR /${RASTERFLOW_INSTALL_PLUGINDIR}
     /${CMAKE_INSTALL_LIBDIR})
file(RELATIVE_PATH RASTERFLOW_PLUGINDIR_FROM_BINDIR /${CMAKE_INSTALL_BINDIR}
     /${RASTERFLOW_INSTALL_PLUGINDIR})
