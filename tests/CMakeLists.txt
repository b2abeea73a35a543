include(GoogleTest)
# One test executable per module folder; each folder's *.cc files are globbed.
function(adaptune_test_dir dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cc)
  if(srcs)
    add_executable(test_${dir} ${srcs})
    target_link_libraries(test_${dir} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
    target_compile_definitions(test_${dir} PRIVATE
      ADAPTUNE_SHARED_DATA_DIR="${ADAPTUNE_SHARED_DATA_DIR}"
      ADAPTUNE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      ADAPTUNE_CLI_PATH="$<TARGET_FILE:adaptune>")
    add_dependencies(test_${dir} adaptune)
    gtest_discover_tests(test_${dir} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
adaptune_test_dir(models adaptune_models Ceres::ceres)
# The .mat tests write files with matio directly to cross-check the own MAT 5 reader and writer.
adaptune_test_dir(data adaptune_data adaptune_data_urdf PkgConfig::MATIO)
adaptune_test_dir(cli adaptune_cli_lib)
# Figures and the HTML report (through the command line); zlib inflates PNG images to tell a
# rendered page from a blank one.
adaptune_test_dir(plot adaptune_cli_lib ZLIB::ZLIB)
if(TARGET adaptune_identify)
  adaptune_test_dir(identify adaptune_identify)
endif()
if(TARGET adaptune_design)
  adaptune_test_dir(design adaptune_design)
endif()
# `mpirun -n N adaptune design` on localhost (tests/mpi); skipped when mpirun is not found or the
# program is built without MPI.
set(_adaptune_mpirun "")
if(ADAPTUNE_MPI AND MPIEXEC_EXECUTABLE)
  set(_adaptune_mpirun "${MPIEXEC_EXECUTABLE}")
endif()
adaptune_test_dir(mpi nlohmann_json::nlohmann_json)
target_compile_definitions(test_mpi PRIVATE ADAPTUNE_MPIRUN="${_adaptune_mpirun}")
target_include_directories(test_mpi PRIVATE ${CMAKE_SOURCE_DIR})

# The install: `cmake --install` into a prefix inside the build tree (fixture), the installed
# program copied elsewhere runs every subcommand, and a consumer project builds against the
# exported package and runs (tests/consumer). Needs the whole project built (`cmake --build`).
set(ADAPTUNE_TEST_PREFIX ${CMAKE_BINARY_DIR}/test-install)
add_test(NAME install.prefix
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_prefix.sh ${CMAKE_BINARY_DIR}
                 ${ADAPTUNE_TEST_PREFIX})
set_tests_properties(install.prefix PROPERTIES FIXTURES_SETUP adaptune_prefix)
add_test(NAME install.relocated
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/relocated_test.sh ${ADAPTUNE_TEST_PREFIX}
                 ${CMAKE_SOURCE_DIR})
add_test(NAME install.consumer
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 ${CMAKE_BINARY_DIR}/test-consumer --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_PREFIX_PATH=${ADAPTUNE_TEST_PREFIX}
                 -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                 "-DCMAKE_CXX_FLAGS=${ADAPTUNE_SANITIZE_FLAGS_TEXT}"
                 --test-command consumer ${CMAKE_SOURCE_DIR}/data/examples/w1_rt_sim.yaml)
set_tests_properties(install.relocated install.consumer PROPERTIES FIXTURES_REQUIRED adaptune_prefix
                     ENVIRONMENT ADAPTUNE_SOLVERS_MODULE=)

# libFuzzer targets and the replay of their regression inputs (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)

# The Python module (cli/python): each tests/python/test_*.py run by Debian's python3 with the
# built module on PYTHONPATH; the tests compare its results with the program's output.
if(ADAPTUNE_BUILD_PYTHON)
  file(GLOB _python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(_test ${_python_tests})
    get_filename_component(_name ${_test} NAME_WE)
    add_test(NAME python.${_name} COMMAND ${Python3_EXECUTABLE} -m unittest -v ${_name}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${_name} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR}/python;PYTHONDONTWRITEBYTECODE=1;ADAPTUNE_CLI=$<TARGET_FILE:adaptune>;ADAPTUNE_SOURCE_DIR=${CMAKE_SOURCE_DIR};ADAPTUNE_SHARED_DATA_DIR=${ADAPTUNE_SHARED_DATA_DIR};ADAPTUNE_SOLVERS_MODULE=")
  endforeach()
endif()
