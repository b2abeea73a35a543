# cli/core/: what a subcommand computes and reports (runs, JSON reports) without the command line,
# shared by the subcommands and the Python module (cli/python).
file(GLOB ADAPTUNE_CLI_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cc)
add_library(adaptune_cli_core STATIC ${ADAPTUNE_CLI_CORE_SOURCES})
target_include_directories(adaptune_cli_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(adaptune_cli_core PUBLIC adaptune_data adaptune_identify adaptune_design
                      nlohmann_json::nlohmann_json)
target_compile_definitions(adaptune_cli_core PRIVATE ADAPTUNE_VERSION="${PROJECT_VERSION}")

# cli/: the adaptune command line (the only place that knows CLI11). The subcommands live in a
# library so tests can run argument vectors in-process; main.cc is a two-line wrapper.
file(GLOB ADAPTUNE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM ADAPTUNE_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(adaptune_cli_lib STATIC ${ADAPTUNE_CLI_SOURCES})
target_include_directories(adaptune_cli_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(adaptune_cli_lib PUBLIC adaptune_cli_core adaptune_plot CLI11::CLI11)
target_compile_definitions(adaptune_cli_lib PRIVATE ADAPTUNE_VERSION="${PROJECT_VERSION}")
# `design` across the ranks of an MPI job (cli/design_ranks.cc, the only file that knows mpi/).
if(ADAPTUNE_MPI)
  target_link_libraries(adaptune_cli_lib PUBLIC adaptune_mpi)
  set_source_files_properties(design_ranks.cc PROPERTIES COMPILE_DEFINITIONS ADAPTUNE_WITH_MPI)
endif()
add_executable(adaptune main.cc)
target_link_libraries(adaptune PRIVATE adaptune_cli_lib)
