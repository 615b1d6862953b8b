# RASTERFLOW_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer on every target (core,
# plugins, CLI, tests) so that dlopen'ed plugins share the one runtime of the executable.
# UB is fatal (-fno-sanitize-recover); run with ASAN_OPTIONS=detect_leaks=1:halt_on_error=1.
#
# RASTERFLOW_FUZZ: libFuzzer targets (clang only) in tests/fuzz. They are instrumented with
# -fsanitize=fuzzer-no-link everywhere (plus ASan/UBSan when RASTERFLOW_SANITIZE is on) and
# linked with -fsanitize=fuzzer.
option(RASTERFLOW_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
option(RASTERFLOW_FUZZ "Build the libFuzzer targets in tests/fuzz (clang)" OFF)

if(RASTERFLOW_SANITIZE)
  # float-cast-overflow (a float → int conversion out of range) is part of clang's
  # "undefined" group but not of GCC's: asked for explicitly.
  set(rf_sanitize_flags -fsanitize=address,undefined,float-cast-overflow
      -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${rf_sanitize_flags} -g)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
  # GCC's -fsanitize=undefined adds code that trips -Wmaybe-uninitialized false positives.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

if(RASTERFLOW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RASTERFLOW_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
