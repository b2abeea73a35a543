# Sanitizer and fuzzer builds (docs/testing.md, "Sanitizers and fuzzing").
#
#   -DADAPTUNE_SANITIZE=address,undefined   every target (libraries, the module, programs, tests)
#                                           built with -fsanitize=<list>; errors abort the test.
#   -DADAPTUNE_BUILD_FUZZERS=ON             the libFuzzer targets under tests/fuzz/ (needs clang
#                                           and a sanitizer list; the libraries get the coverage
#                                           instrumentation libFuzzer steers by).
# scripts/sanitize.sh and scripts/fuzz.sh configure, build and run both.
set(ADAPTUNE_SANITIZE_FLAGS_TEXT "")
set(ADAPTUNE_SANITIZE "" CACHE STRING
    "Sanitizers for every target, a -fsanitize list such as address,undefined (empty: none)")
option(ADAPTUNE_BUILD_FUZZERS "Build the libFuzzer targets (tests/fuzz; clang only)" OFF)

if(ADAPTUNE_SANITIZE)
  # Stop at the first report (UBSan would otherwise print and continue), keep frames for the
  # stack traces, and no tail calls that hide the caller.
  set(_adaptune_sanitize_flags -fsanitize=${ADAPTUNE_SANITIZE} -fno-sanitize-recover=all
                               -fno-omit-frame-pointer -fno-optimize-sibling-calls)
  add_compile_options(${_adaptune_sanitize_flags})
  add_link_options(${_adaptune_sanitize_flags})
  # For projects built against this build's install (tests/consumer).
  list(JOIN _adaptune_sanitize_flags " " ADAPTUNE_SANITIZE_FLAGS_TEXT)
  message(STATUS "adaptune: sanitizers ${ADAPTUNE_SANITIZE}")
endif()

if(ADAPTUNE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ADAPTUNE_BUILD_FUZZERS needs clang (libFuzzer), e.g. "
                        "-DCMAKE_CXX_COMPILER=clang++; this is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(NOT ADAPTUNE_SANITIZE)
    message(FATAL_ERROR "ADAPTUNE_BUILD_FUZZERS needs sanitizers to detect errors, e.g. "
                        "-DADAPTUNE_SANITIZE=address,undefined")
  endif()
  # Coverage feedback from every library; the fuzz targets add -fsanitize=fuzzer (the driver).
  add_compile_options(-fsanitize=fuzzer-no-link)
  string(APPEND ADAPTUNE_SANITIZE_FLAGS_TEXT " -fsanitize=fuzzer-no-link")
endif()

# With clang the sanitizer runtimes are linked into programs only; a shared module refers to
# them as undefined symbols that the loading program provides.
set(ADAPTUNE_SANITIZER_RUNTIME_IN_PROGRAM OFF)
if(ADAPTUNE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(ADAPTUNE_SANITIZER_RUNTIME_IN_PROGRAM ON)
endif()
