# cli/: the adaptune command line (the only place that knows CLI11). The subcommands live in a
# library so tests can run argument vectors in-process; main.cc is a two-line wrapper.
file(GLOB ADAPTUNE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM ADAPTUNE_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(adaptune_cli_lib STATIC ${ADAPTUNE_CLI_SOURCES})
target_include_directories(adaptune_cli_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(adaptune_cli_lib PUBLIC adaptune_data adaptune_plot adaptune_identify adaptune_design
                      CLI11::CLI11)
target_compile_definitions(adaptune_cli_lib PRIVATE ADAPTUNE_VERSION="${PROJECT_VERSION}")
add_executable(adaptune main.cc)
target_link_libraries(adaptune PRIVATE adaptune_cli_lib)
