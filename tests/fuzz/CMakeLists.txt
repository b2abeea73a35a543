# Fuzzing (docs/testing.md, "Fuzzing"). The entry functions (fuzz_<library>.cc) are built in
# every build: test_fuzz_replay runs the seed and regression inputs through them. The libFuzzer
# programs fuzz_<target> only with ADAPTUNE_BUILD_FUZZERS (clang; scripts/fuzz.sh); each links
# only the libraries its reader needs.
add_library(adaptune_fuzz_data STATIC fuzz_data.cc fuzz_logs.cc)
target_link_libraries(adaptune_fuzz_data PUBLIC adaptune_data)
add_library(adaptune_fuzz_identify STATIC fuzz_identify.cc)
target_link_libraries(adaptune_fuzz_identify PUBLIC adaptune_identify)
add_library(adaptune_fuzz_design STATIC fuzz_design.cc)
target_link_libraries(adaptune_fuzz_design PUBLIC adaptune_design)
foreach(lib data identify design)
  target_compile_definitions(adaptune_fuzz_${lib} PRIVATE ADAPTUNE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()

add_executable(test_fuzz_replay replay_test.cc fuzz_targets.cc)
target_link_libraries(test_fuzz_replay PRIVATE adaptune_fuzz_data adaptune_fuzz_identify
                      adaptune_fuzz_design GTest::gtest GTest::gtest_main)
target_compile_definitions(test_fuzz_replay PRIVATE ADAPTUNE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_fuzz_replay DISCOVERY_TIMEOUT 60)

if(ADAPTUNE_BUILD_FUZZERS)
  # The logged-run readers (CSV, MAT 5 and the matio back end behind them) need nothing of
  # models/: the csv and mat5 fuzzers compile them directly instead of linking adaptune_data,
  # so that they build without the whole project.
  set(_log_sources csv.cc mat.cc mat5.cc matio_backend.cc logged_run.cc atomic_write.cc)
  list(TRANSFORM _log_sources PREPEND ${CMAKE_SOURCE_DIR}/data/)
  add_library(adaptune_fuzz_logs STATIC fuzz_logs.cc ${_log_sources})
  target_include_directories(adaptune_fuzz_logs PUBLIC ${CMAKE_SOURCE_DIR}
                             PRIVATE ${MATIO_INCLUDE_DIRS})
  target_link_libraries(adaptune_fuzz_logs PRIVATE ZLIB::ZLIB ${CMAKE_DL_LIBS})
  target_compile_definitions(adaptune_fuzz_logs PRIVATE ADAPTUNE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # matio's soname, as data/CMakeLists.txt found it.
  get_source_file_property(_matio_definitions ${CMAKE_SOURCE_DIR}/data/matio_backend.cc
                           DIRECTORY ${CMAKE_SOURCE_DIR}/data COMPILE_DEFINITIONS)
  set_source_files_properties(${CMAKE_SOURCE_DIR}/data/matio_backend.cc PROPERTIES
                              COMPILE_DEFINITIONS "${_matio_definitions}")

  # target, entry function, library
  set(_fuzz_targets sim_config FuzzSimConfig data  identify_spec FuzzIdentifySpec identify
                    design_problem FuzzDesignProblem design  csv FuzzCsv logs  mat5 FuzzMat5 logs)
  set(_fuzzers "")
  while(_fuzz_targets)
    list(POP_FRONT _fuzz_targets target entry lib)
    add_executable(fuzz_${target} fuzz_main.cc)
    target_link_libraries(fuzz_${target} PRIVATE adaptune_fuzz_${lib})
    target_compile_definitions(fuzz_${target} PRIVATE ADAPTUNE_FUZZ_ENTRY=${entry})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    list(APPEND _fuzzers fuzz_${target})
  endwhile()
  add_custom_target(fuzzers DEPENDS ${_fuzzers})
endif()
