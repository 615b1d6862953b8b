# libFuzzer targets (configure with clang and -DRASTERFLOW_FUZZ=ON; `make fuzz` runs them).
# Their entry points are in FuzzTargets.h; FuzzRegressionTest replays regressions/ through
# the same functions in the ordinary test suite.
foreach(target graph mesh)
  string(SUBSTRING ${target} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${target} 1 -1 rest)
  add_executable(fuzz_${target} Fuzz${first}${rest}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE RasterFlow::core RasterFlow::warnings)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${target} PRIVATE
    RF_NODES_PLUGIN="$<TARGET_FILE:rfplugin_nodes>")
endforeach()
add_dependencies(fuzz_graph rfplugin_nodes)
