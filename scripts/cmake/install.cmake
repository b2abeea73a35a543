# Installation: the `adaptune` program, the optimiser module, the libraries with their headers
# and an exported CMake package (find_package(adaptune) -> adaptune::models, adaptune::data,
# adaptune::identify, adaptune::design), the man page and bash completion generated from the
# built program's --help, and the Debian packages (CPack): `adaptune` (runtime) and
# `adaptune-dev` (libraries, headers, CMake package).
include(CMakePackageConfigHelpers)

set(ADAPTUNE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/adaptune)

install(TARGETS adaptune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(FILES ${CMAKE_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME copyright
        COMPONENT runtime)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/data/examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/adaptune/examples
        COMPONENT runtime)

set(_adaptune_libraries adaptune_models adaptune_data adaptune_data_urdf)
foreach(_lib adaptune_identify adaptune_design)
  if(TARGET ${_lib})
    list(APPEND _adaptune_libraries ${_lib})
  endif()
endforeach()
install(TARGETS ${_adaptune_libraries} EXPORT adaptuneTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${ADAPTUNE_INSTALL_INCLUDEDIR})
foreach(_dir models data identify design)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/${_dir}/ DESTINATION ${ADAPTUNE_INSTALL_INCLUDEDIR}/${_dir}
          COMPONENT dev FILES_MATCHING PATTERN "*.h")
endforeach()
install(EXPORT adaptuneTargets NAMESPACE adaptune:: DESTINATION ${ADAPTUNE_CMAKE_DIR}
        COMPONENT dev)

# The static libraries' private dependencies (zlib, OpenSSL) are link dependencies of the
# consumer, so the package config finds them too.
configure_package_config_file(${CMAKE_SOURCE_DIR}/scripts/cmake/adaptuneConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/adaptuneConfig.cmake
                              INSTALL_DESTINATION ${ADAPTUNE_CMAKE_DIR}
                              PATH_VARS CMAKE_INSTALL_LIBDIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/adaptuneConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/adaptuneConfig.cmake
              ${CMAKE_BINARY_DIR}/adaptuneConfigVersion.cmake
        DESTINATION ${ADAPTUNE_CMAKE_DIR} COMPONENT dev)

# Man page and bash completion, generated from `adaptune --help` and every subcommand's --help
# (scripts/cmake/gen_docs.sh), so they cannot drift from the options CLI11 parses.
set(ADAPTUNE_DOCS_DIR ${CMAKE_BINARY_DIR}/docs-gen)
add_custom_command(
  OUTPUT ${ADAPTUNE_DOCS_DIR}/adaptune.1 ${ADAPTUNE_DOCS_DIR}/adaptune.1.gz
         ${ADAPTUNE_DOCS_DIR}/adaptune.bash
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/cmake/gen_docs.sh $<TARGET_FILE:adaptune> ${ADAPTUNE_DOCS_DIR}
          ${PROJECT_VERSION}
  DEPENDS adaptune ${CMAKE_SOURCE_DIR}/scripts/cmake/gen_docs.sh
  COMMENT "Generating the adaptune man page and bash completion from --help"
  VERBATIM)
add_custom_target(adaptune_docs ALL DEPENDS ${ADAPTUNE_DOCS_DIR}/adaptune.1.gz
                                            ${ADAPTUNE_DOCS_DIR}/adaptune.bash)
install(FILES ${ADAPTUNE_DOCS_DIR}/adaptune.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1
        COMPONENT runtime)
install(FILES ${ADAPTUNE_DOCS_DIR}/adaptune.bash
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME adaptune
        COMPONENT runtime)

# ---------------------------------------------------------------------------------------------
# Debian packages: `cpack -G DEB` in the build folder (or `cmake --build build --target package`).
set(CPACK_PACKAGE_NAME adaptune)
set(CPACK_PACKAGE_VENDOR "the adaptune authors")
set(CPACK_PACKAGE_CONTACT "the adaptune authors <adaptune@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "identify servo plants, design and analyse adaptive controllers, emit controller configs")
set(CPACK_RESOURCE_FILE_LICENSE ${CMAKE_SOURCE_DIR}/LICENSE)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
if(ADAPTUNE_BUILD_PYTHON)
  list(APPEND CPACK_COMPONENTS_ALL python)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://example.invalid/adaptune")
# Runtime: the shared-library dependencies of the program and the optimiser module (Ceres,
# yaml-cpp, zlib, OpenSSL, NLopt, Ipopt, ...) come from dpkg-shlibdeps. matio is dlopen'ed for
# MAT 4 and 7.3 files only, so it is recommended rather than required.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME adaptune)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# PLplot loads its cairo drivers (SVG, PNG figures) as plug-ins, which dpkg-shlibdeps cannot see.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS plplot-driver-cairo)
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION
    "command-line toolkit for control engineers\n From logged runs adaptune fits plant parameters (identify), analyses closed-loop poles\n and observers, optimises PD / Slotine-Li gains under pole constraints (design) and emits\n ros2_control, C header, URDF and MuJoCo snippets (emit).")
find_program(ADAPTUNE_DPKG dpkg)
if(ADAPTUNE_DPKG AND ADAPTUNE_MATIO_LIBRARY)
  file(REAL_PATH "${ADAPTUNE_MATIO_LIBRARY}" _matio_real)
  execute_process(COMMAND ${ADAPTUNE_DPKG} -S "${_matio_real}"
                  OUTPUT_VARIABLE _matio_owner ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(_matio_owner MATCHES "^([^:,]+)[:,]")
    set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "${CMAKE_MATCH_1}")
  endif()
endif()
# Development: static libraries, headers, CMake package; their users need the headers and
# libraries of the dependencies the package config finds.
set(CPACK_DEBIAN_DEV_PACKAGE_NAME adaptune-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(_dev_depends "adaptune (= ${PROJECT_VERSION})" libeigen3-dev libboost-dev libceres-dev
                 libyaml-cpp-dev nlohmann-json3-dev zlib1g-dev)
if(ADAPTUNE_HAVE_OPENSSL)
  list(APPEND _dev_depends libssl-dev)
endif()
list(JOIN _dev_depends ", " CPACK_DEBIAN_DEV_PACKAGE_DEPENDS)
set(CPACK_DEBIAN_DEV_DESCRIPTION
    "adaptune libraries and CMake package\n Static libraries adaptune::models, adaptune::data, adaptune::identify and adaptune::design\n with their headers, for find_package(adaptune).")
# Python (when built): the module (cli/python) for the python3 minor version it was built with
# (its file name carries that ABI); it loads the optimiser module of the runtime package.
if(ADAPTUNE_BUILD_PYTHON)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-adaptune)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
  math(EXPR _python_next_minor "${Python3_VERSION_MINOR} + 1")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS
      "adaptune (= ${PROJECT_VERSION}), python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< ${Python3_VERSION_MAJOR}.${_python_next_minor}), python3-numpy")
  set(CPACK_DEBIAN_PYTHON_DESCRIPTION
      "adaptune for Python scripts\n The adaptune module: simulate, identify, poles, gamma_sweep and design on adaptune's\n YAML configs, returning the command line's reports as dicts with numpy arrays.")
endif()
include(CPack)
