add_executable(rasterflow main.cpp Commands.cpp Probes.cpp Compare.cpp)
target_link_libraries(rasterflow PRIVATE RasterFlow::core RasterFlow::warnings CLI11::CLI11)
if(RASTERFLOW_WITH_VTK)
  target_sources(rasterflow PRIVATE TradeoffPlot.cpp)
  target_link_libraries(rasterflow PRIVATE ${VTK_LIBRARIES})
  vtk_module_autoinit(TARGETS rasterflow MODULES ${VTK_LIBRARIES})
else()
  target_sources(rasterflow PRIVATE TradeoffPlotNoVtk.cpp)
endif()
target_compile_definitions(rasterflow PRIVATE RF_WITH_VTK=$<BOOL:${RASTERFLOW_WITH_VTK}>)

# VTK at the edges (STYLE.md 12): port values as VTK data sets and files (probes, the sink.vtk
# plugin, the viewer) and the viewer behind `view` and `inspect`.
if(RASTERFLOW_WITH_VTK)
  add_library(rasterflow_vtkdata STATIC VtkData.cpp)
  add_library(RasterFlow::vtkdata ALIAS rasterflow_vtkdata)
  target_link_libraries(rasterflow_vtkdata PUBLIC RasterFlow::core VTK::CommonCore
                        VTK::CommonDataModel VTK::IOXML PRIVATE RasterFlow::warnings)
  target_sources(rasterflow PRIVATE VtkCommands.cpp VtkView.cpp)
  target_link_libraries(rasterflow PRIVATE RasterFlow::vtkdata)
else()
  target_sources(rasterflow PRIVATE VtkCommandsStub.cpp)
endif()
