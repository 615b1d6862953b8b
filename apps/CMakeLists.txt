add_executable(rasterflow main.cpp Commands.cpp Probes.cpp Compare.cpp Graphviz.cpp Report.cpp)
target_link_libraries(rasterflow PRIVATE RasterFlow::core RasterFlow::warnings CLI11::CLI11)
target_compile_definitions(rasterflow PRIVATE RASTERFLOW_VERSION="${PROJECT_VERSION}")
if(RASTERFLOW_WITH_VTK)
  target_sources(rasterflow PRIVATE TradeoffPlot.cpp)
  target_link_libraries(rasterflow PRIVATE ${VTK_LIBRARIES})
  vtk_module_autoinit(TARGETS rasterflow MODULES ${VTK_LIBRARIES})
else()
  target_sources(rasterflow PRIVATE TradeoffPlotNoVtk.cpp)
endif()
target_compile_definitions(rasterflow PRIVATE RF_WITH_VTK=$<BOOL:${RASTERFLOW_WITH_VTK}>)

# The viewer behind `view` and `inspect`, and probes as VTK files (RasterFlow::vtkdata, vtk/).
if(RASTERFLOW_WITH_VTK)
  target_sources(rasterflow PRIVATE VtkCommands.cpp VtkView.cpp)
  target_link_libraries(rasterflow PRIVATE RasterFlow::vtkdata)
else()
  target_sources(rasterflow PRIVATE VtkCommandsStub.cpp)
endif()

# Sort-last rendering over MPI (`mpirun -np N rasterflow run`): the binary-swap composite and the
# distributed run, and compare's variants spread over the ranks; without MPI a run or compare
# started by mpirun with several ranks is refused.
if(RASTERFLOW_WITH_MPI)
  target_sources(rasterflow PRIVATE Distributed.cpp DistributedCompare.cpp MpiComposite.cpp)
  target_link_libraries(rasterflow PRIVATE MPI::MPI_C)
  # The C API only: mpi.h would otherwise pull in OpenMPI's deprecated C++ bindings.
  target_compile_definitions(rasterflow PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
else()
  target_sources(rasterflow PRIVATE DistributedNoMpi.cpp)
endif()
