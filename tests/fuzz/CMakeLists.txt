# Fuzzing (docs/testing.md, "Fuzzing"). The entry functions (fuzz_targets.cc) are built in every
# build: test_fuzz_replay runs the seed and regression inputs through them. The libFuzzer
# programs fuzz_<target> only with ADAPTUNE_BUILD_FUZZERS (clang; scripts/fuzz.sh).
add_library(adaptune_fuzz_targets STATIC fuzz_targets.cc)
target_link_libraries(adaptune_fuzz_targets PUBLIC adaptune_data adaptune_identify adaptune_design)
target_compile_definitions(adaptune_fuzz_targets PRIVATE ADAPTUNE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(test_fuzz_replay replay_test.cc)
target_link_libraries(test_fuzz_replay PRIVATE adaptune_fuzz_targets GTest::gtest GTest::gtest_main)
target_compile_definitions(test_fuzz_replay PRIVATE ADAPTUNE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_fuzz_replay DISCOVERY_TIMEOUT 60)

if(ADAPTUNE_BUILD_FUZZERS)
  foreach(target sim_config identify_spec design_problem csv mat5)
    add_executable(fuzz_${target} fuzz_main.cc)
    target_link_libraries(fuzz_${target} PRIVATE adaptune_fuzz_targets)
    target_compile_definitions(fuzz_${target} PRIVATE ADAPTUNE_FUZZ_TARGET="${target}")
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    list(APPEND _fuzzers fuzz_${target})
  endforeach()
  add_custom_target(fuzzers DEPENDS ${_fuzzers})
endif()
