cmake_minimum_required(VERSION 3.20)
project(RasterFlow VERSION 0.1.0 LANGUAGES C CXX)

option(RASTERFLOW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RASTERFLOW_BUILD_BENCH "Build the benchmarks (Google Benchmark cases, the Mesa peer)" ON)
option(RASTERFLOW_WITH_VTK "Build the VTK sink, probes and viewer" ON)
option(RASTERFLOW_WITH_EMBREE "Build visibility.embree (Intel Embree 3, libembree-dev)" ON)
option(RASTERFLOW_WITH_MPI "Render sort-last over MPI (OpenMPI, libopenmpi-dev) when it is found" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# The CLI, the core library and every plugin land in one folder: plugins are found next to
# the executable.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)
set(CMAKE_BUILD_RPATH "$ORIGIN")

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(RasterflowInstallDirs) # the installed tree's folders and the RPATHs between them
include(RasterflowHelpers)
include(Sanitizers) # RASTERFLOW_SANITIZE, RASTERFLOW_FUZZ

find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate) # the PNG writer's Adler-32
find_package(JPEG REQUIRED) # textures: libjpeg-turbo
find_package(Threads REQUIRED)
find_package(TBB REQUIRED) # the thread pool of the geometry stages

if(RASTERFLOW_WITH_VTK)
  # VTK 9.1's config needs MPI's C component found first on Debian.
  find_package(MPI COMPONENTS C)
  find_package(VTK COMPONENTS CommonCore CommonDataModel IOXML IOImage RenderingCore
               RenderingOpenGL2 RenderingAnnotation RenderingContextOpenGL2 ChartsCore CommonColor
               ViewsContext2D InteractionStyle RenderingFreeType InteractionWidgets)
  if(NOT VTK_FOUND)
    message(WARNING "VTK not found: building without sink.vtk, probes to VTK files and the viewer")
    set(RASTERFLOW_WITH_VTK OFF)
  endif()
endif()

if(RASTERFLOW_WITH_MPI)
  find_package(MPI COMPONENTS C)
  if(NOT MPI_C_FOUND)
    message(STATUS "MPI not found (libopenmpi-dev): building without sort-last rendering over MPI")
    set(RASTERFLOW_WITH_MPI OFF)
  endif()
endif()

if(RASTERFLOW_WITH_EMBREE)
  find_package(embree 3 QUIET)
  if(NOT embree_FOUND)
    message(STATUS "Embree 3 not found (libembree-dev): building without visibility.embree")
    set(RASTERFLOW_WITH_EMBREE OFF)
  endif()
endif()

add_subdirectory(core)
if(RASTERFLOW_WITH_VTK)
  add_subdirectory(vtk) # RasterFlow::vtkdata, for the CLI and the sink.vtk plugin
endif()
add_subdirectory(nodes)
add_subdirectory(plugins)
add_subdirectory(apps)

include(RasterflowInstall) # cmake --install: the CLI, its plugins, headers, RasterFlowConfig

if(RASTERFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RASTERFLOW_BUILD_BENCH)
  add_subdirectory(bench)
endif()
