# One step of the Sdk.* tests (tests/sdk/CMakeLists.txt), run with cmake -P:
#   STEP=install  cmake --install the build into SDK_DIR/prefix and check the tree's layout
#   STEP=build    configure and build plugins/example alone against the prefix
#   STEP=run      run the installed rasterflow on tint.json, which names the plugin
set(prefix ${SDK_DIR}/prefix)
set(plugin_build ${SDK_DIR}/example-build)
set(rasterflow ${prefix}/${BINDIR}/rasterflow)

# Runs a command, fails the test unless it exits with `expected`; its output in `out`.
function(run_checked expected out)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT rc STREQUAL expected)
    string(REPLACE ";" " " line "${ARGN}")
    message(FATAL_ERROR "${line}\nexited ${rc}, expected ${expected}\n"
                        "--- stdout ---\n${stdout}\n--- stderr ---\n${stderr}")
  endif()
  set(${out} "${stdout}${stderr}" PARENT_SCOPE)
endfunction()

function(expect_file file)
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "missing: ${file}")
  endif()
endfunction()

function(expect_match text regex)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "expected output matching \"${regex}\", got:\n${text}")
  endif()
endfunction()

# The installed binary finds its libraries through its RPATH and its plugins from its own
# folder: nothing from the environment.
set(clean_env ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH --unset=RASTERFLOW_PLUGIN_PATH)

if(STEP STREQUAL "install")
  file(REMOVE_RECURSE ${prefix})
  run_checked(0 out ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
  foreach(f ${BINDIR}/rasterflow ${PLUGINDIR}/rfplugin_nodes.so
            ${INCLUDEDIR}/core/engine/Registry.h ${INCLUDEDIR}/core/Values.h
            ${CMAKEDIR}/RasterFlowConfig.cmake ${CMAKEDIR}/RasterFlowConfigVersion.cmake
            ${CMAKEDIR}/RasterFlowTargets.cmake ${CMAKEDIR}/RasterFlowPlugin.cmake)
    expect_file(${prefix}/${f})
  endforeach()
  run_checked(0 version ${clean_env} ${rasterflow} --version)
  expect_match("${version}" "^rasterflow ${VERSION} \\(plugin ABI [0-9]+\\)\n$")
  # The built-in nodes load from the installed plugin folder, with no option.
  run_checked(0 nodes ${clean_env} ${rasterflow} nodes)
  expect_match("${nodes}" "\nsource\\.mesh — ")
  expect_match("${nodes}" "\nsink\\.image — ")

elseif(STEP STREQUAL "build")
  file(REMOVE_RECURSE ${plugin_build})
  set(configure ${CMAKE_COMMAND} -S ${SOURCE_DIR}/plugins/example -B ${plugin_build}
      -G ${GENERATOR} -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
      -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)
  if(CXX_LAUNCHER)
    list(APPEND configure -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER})
  endif()
  if(BUILD_TYPE)
    list(APPEND configure -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
  endif()
  run_checked(0 out ${configure})
  run_checked(0 out ${CMAKE_COMMAND} --build ${plugin_build})
  expect_file(${plugin_build}/rfplugin_example.so)
  # It was built against the installed tree, not this build's.
  file(READ ${plugin_build}/CMakeCache.txt cache)
  expect_match("${cache}" "RasterFlow_DIR:PATH=${prefix}/${CMAKEDIR}")
  # What the headers need came with RasterFlow::core: the installed include folder, C++20 and
  # GLM's layout definition (without it glm::vec would differ between plugin and engine).
  file(READ ${plugin_build}/compile_commands.json commands)
  expect_match("${commands}" "-DGLM_FORCE_XYZW_ONLY")
  expect_match("${commands}" "-std=(c|gnu)\\+\\+(20|2a)")
  expect_match("${commands}" "-isystem ${prefix}/${INCLUDEDIR}|-I${prefix}/${INCLUDEDIR}")

elseif(STEP STREQUAL "run")
  set(graph ${SOURCE_DIR}/tests/cli/graphs/tint.json)
  set(out_dir ${SDK_DIR}/out)
  file(REMOVE_RECURSE ${out_dir})
  # The graph names "example"; --plugin-path says where to look it up.
  run_checked(0 out ${clean_env} ${rasterflow} run ${graph} --plugin-path ${plugin_build}
              -o ${out_dir}/flag -q)
  expect_file(${out_dir}/flag/tinted.png)
  expect_file(${out_dir}/flag/stats.json)
  file(READ ${out_dir}/flag/stats.json stats) # the plugin's node ran
  expect_match("${stats}" "\"type\": \"example\\.tint\"")
  # The same through RASTERFLOW_PLUGIN_PATH.
  run_checked(0 out ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH
              RASTERFLOW_PLUGIN_PATH=${plugin_build} ${rasterflow} run ${graph} -o ${out_dir}/env -q)
  expect_file(${out_dir}/env/tinted.png)
  # Not on the plugin path: refused, naming the folders searched.
  run_checked(2 out ${clean_env} ${rasterflow} validate ${graph})
  expect_match("${out}" "error: no plugin \"example\": rfplugin_example\\.so is not in any of ")
  expect_match("${out}" "${prefix}/${PLUGINDIR} \\(the installed plugin folder\\)")
  # --plugin NAME on a verb that takes no graph.
  run_checked(0 nodes ${clean_env} ${rasterflow} nodes --plugin example --plugin-path ${plugin_build})
  expect_match("${nodes}" "\nexample\\.tint — ")

else()
  message(FATAL_ERROR "STEP must be install, build or run, got \"${STEP}\"")
endif()
