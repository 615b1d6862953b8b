add_executable(rasterflow main.cpp Commands.cpp Probes.cpp)
target_link_libraries(rasterflow PRIVATE RasterFlow::core RasterFlow::warnings CLI11::CLI11)
