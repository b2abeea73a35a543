# design/: linearisation and poles, observer design, controller optimisation (NLopt, Ipopt).
file(GLOB ADAPTUNE_DESIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
# The NLopt and Ipopt backends of the optimiser are a module loaded with dlopen on the first
# Minimize call (design/optimizer_backend.h, docs/optimizer.md "How the backends are loaded"), so
# that no program links libnlopt or libipopt (with MUMPS and SCOTCH) and `simulate`,
# `identify` and `poles` start without loading them. Only these files include NLopt or Ipopt.
set(ADAPTUNE_SOLVERS_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/optimizer_nlopt.cc ${CMAKE_CURRENT_SOURCE_DIR}/optimizer_ipopt.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/optimizer_solvers.cc)
list(REMOVE_ITEM ADAPTUNE_DESIGN_SOURCES ${ADAPTUNE_SOLVERS_SOURCES})
if(ADAPTUNE_DESIGN_SOURCES)
  add_library(adaptune_solvers MODULE ${ADAPTUNE_SOLVERS_SOURCES})
  target_include_directories(adaptune_solvers PRIVATE ${CMAKE_SOURCE_DIR} ${NLOPT_INCLUDE_DIRS})
  target_link_libraries(adaptune_solvers PRIVATE ${NLOPT_LIBRARIES} PkgConfig::IPOPT)
  # One exported symbol (adaptune_solvers_table); every reference resolved at link time, since
  # the module must not depend on symbols of the program that loads it.
  set_target_properties(adaptune_solvers PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                    VISIBILITY_INLINES_HIDDEN ON)
  # (Except the sanitizer runtime's symbols in a clang sanitizer build: the program holds them.)
  if(NOT ADAPTUNE_SANITIZER_RUNTIME_IN_PROGRAM)
    target_link_options(adaptune_solvers PRIVATE "LINKER:--no-undefined")
  endif()

  add_library(adaptune_design STATIC ${ADAPTUNE_DESIGN_SOURCES})
  target_include_directories(adaptune_design PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                                                   $<INSTALL_INTERFACE:${ADAPTUNE_INSTALL_INCLUDEDIR}>)
  # adaptune_data_urdf: the excitation spec reads the chain from a URDF (design/excitation_spec.cc).
  target_link_libraries(adaptune_design PUBLIC adaptune_data adaptune_data_urdf Ceres::ceres
                        ${CMAKE_DL_LIBS})
  # Where LoadSolvers (design/optimizer.cc) looks for the module: by this file name, first at
  # this path relative to the running program (the installed layout bin/ -> lib/adaptune/), then
  # through the program's RUNPATH. In the build tree every program gets the module's build
  # folder in its RUNPATH (CMAKE_BUILD_RPATH, top-level CMakeLists.txt), which the install
  # removes; programs linked to the installed package get the installed folder
  # (scripts/cmake/adaptuneConfig.cmake.in).
  file(RELATIVE_PATH _solvers_relative "${CMAKE_INSTALL_FULL_BINDIR}"
       "${CMAKE_INSTALL_FULL_LIBDIR}/adaptune")
  target_compile_definitions(adaptune_design
                             PRIVATE ADAPTUNE_SOLVERS_MODULE_NAME="$<TARGET_FILE_NAME:adaptune_solvers>"
                                     ADAPTUNE_SOLVERS_RELATIVE_DIR="${_solvers_relative}")
  add_dependencies(adaptune_design adaptune_solvers)
  set_target_properties(adaptune_design PROPERTIES EXPORT_NAME design)

  install(TARGETS adaptune_solvers LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/adaptune
                                   COMPONENT runtime)
endif()
