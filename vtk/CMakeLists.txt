# VTK at the edges (STYLE.md 12): port values as VTK data sets and files, shared by the CLI
# (probes, `view`, `inspect`) and the sink.vtk plugin. The stages never see it.
add_library(rasterflow_vtkdata STATIC VtkData.cpp)
add_library(RasterFlow::vtkdata ALIAS rasterflow_vtkdata)
target_link_libraries(rasterflow_vtkdata PUBLIC RasterFlow::core VTK::CommonCore
                      VTK::CommonDataModel VTK::IOXML PRIVATE RasterFlow::warnings)
