# cli/python/: the `adaptune` Python module (docs/python.md). It calls the functions the
# subcommands call (cli/core/), so its numbers are the command line's.
pybind11_add_module(adaptune_python MODULE NO_EXTRAS module.cc to_python.cc)
target_link_libraries(adaptune_python PRIVATE adaptune_cli_core)
# Only the module's entry point is exported, not the symbols of the static libraries in it.
target_link_options(adaptune_python PRIVATE "LINKER:--exclude-libs,ALL")
# In the build tree the module is build/python/adaptune.<abi>.so (PYTHONPATH=build/python).
set_target_properties(adaptune_python PROPERTIES OUTPUT_NAME adaptune
                                                 LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)

# Installed into Debian's dist-packages folder for python3 under the prefix. `design` then finds
# the optimiser module relative to this module's file (lib/adaptune beside it; module.cc,
# SolversBesideModule), in the build tree through the build RPATH (design/).
set(ADAPTUNE_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Folder (relative to the prefix) the Python module is installed into")
file(RELATIVE_PATH _solvers_from_python "${CMAKE_INSTALL_PREFIX}/${ADAPTUNE_PYTHON_INSTALL_DIR}"
     "${CMAKE_INSTALL_FULL_LIBDIR}/adaptune")
target_compile_definitions(
  adaptune_python PRIVATE ADAPTUNE_VERSION="${PROJECT_VERSION}"
                          ADAPTUNE_PYTHON_SOLVERS_RELATIVE_DIR="${_solvers_from_python}"
                          ADAPTUNE_SOLVERS_MODULE_NAME="$<TARGET_FILE_NAME:adaptune_solvers>")
install(TARGETS adaptune_python LIBRARY DESTINATION ${ADAPTUNE_PYTHON_INSTALL_DIR}
        COMPONENT python)
