# Tests that need VTK: reading probes and sink.vtk files back, and (under a virtual X server)
# the viewer's screenshots. Built only with RASTERFLOW_WITH_VTK.
file(GLOB vtk_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
add_executable(rasterflow_vtk_tests ${vtk_test_sources})
target_link_libraries(rasterflow_vtk_tests PRIVATE RasterFlow::core RasterFlow::vtkdata
                      RasterFlow::warnings GTest::gtest_main VTK::IOXML)
target_compile_definitions(rasterflow_vtk_tests PRIVATE RF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RF_BIN_DIR="${PROJECT_BINARY_DIR}/bin" RF_BUILD_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(rasterflow_vtk_tests rasterflow rfplugin_nodes rfplugin_vtk)

# Files and command line without a display.
add_test(NAME vtk.files COMMAND rasterflow_vtk_tests --gtest_filter=VtkFiles*:VtkCli*
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# Rendering needs X (VTK here has no EGL/OSMesa): run under xvfb-run, or skip saying why.
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME vtk.render COMMAND ${XVFB_RUN} -a -s "-screen 0 1920x1080x24"
           $<TARGET_FILE:rasterflow_vtk_tests> --gtest_filter=VtkRender*
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
else()
  add_test(NAME vtk.render COMMAND rasterflow_vtk_tests --gtest_filter=VtkRender*
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(vtk.render PROPERTIES ENVIRONMENT RF_NO_XVFB=1)
endif()
set_tests_properties(vtk.render PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
