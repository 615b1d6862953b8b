# The installed tree as a third party sees it, in three steps that share a fixture: install this
# build into a prefix inside the build folder, build plugins/example on its own against it
# (find_package(RasterFlow)), and run the installed rasterflow with that plugin.
set(sdk_dir ${PROJECT_BINARY_DIR}/sdk-test)
set(sdk_args -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSDK_DIR=${sdk_dir}
    -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DBINDIR=${CMAKE_INSTALL_BINDIR} -DPLUGINDIR=${RASTERFLOW_INSTALL_PLUGINDIR}
    -DINCLUDEDIR=${RASTERFLOW_INSTALL_INCLUDEDIR} -DCMAKEDIR=${RASTERFLOW_INSTALL_CMAKEDIR}
    -DVERSION=${PROJECT_VERSION})

add_test(NAME Sdk.Install COMMAND ${CMAKE_COMMAND} ${sdk_args} -DSTEP=install
         -P ${CMAKE_CURRENT_SOURCE_DIR}/OutOfTreePlugin.cmake)
add_test(NAME Sdk.BuildExamplePluginOutOfTree COMMAND ${CMAKE_COMMAND} ${sdk_args} -DSTEP=build
         -P ${CMAKE_CURRENT_SOURCE_DIR}/OutOfTreePlugin.cmake)
add_test(NAME Sdk.RunInstalledWithThePlugin COMMAND ${CMAKE_COMMAND} ${sdk_args} -DSTEP=run
         -P ${CMAKE_CURRENT_SOURCE_DIR}/OutOfTreePlugin.cmake)
set_tests_properties(Sdk.Install PROPERTIES FIXTURES_SETUP sdk_installed)
set_tests_properties(Sdk.BuildExamplePluginOutOfTree PROPERTIES
  FIXTURES_REQUIRED sdk_installed FIXTURES_SETUP sdk_plugin)
set_tests_properties(Sdk.RunInstalledWithThePlugin PROPERTIES
  FIXTURES_REQUIRED "sdk_installed;sdk_plugin")
set_tests_properties(Sdk.Install Sdk.BuildExamplePluginOutOfTree Sdk.RunInstalledWithThePlugin
  PROPERTIES TIMEOUT 600)
