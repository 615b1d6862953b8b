# sink.vtk: needs VTK, so it is a plugin of its own, built only with RASTERFLOW_WITH_VTK and put
# next to the executable (bin/) so it loads by default.
if(NOT RASTERFLOW_WITH_VTK)
  return()
endif()
rasterflow_add_plugin(rfplugin_vtk SOURCES VtkSink.cpp LIBRARIES RasterFlow::vtkdata)
