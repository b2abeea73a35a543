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
  target_link_options(adaptune_solvers PRIVATE "LINKER:--no-undefined")

  add_library(adaptune_design STATIC ${ADAPTUNE_DESIGN_SOURCES})
  target_include_directories(adaptune_design PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(adaptune_design PUBLIC adaptune_data Ceres::ceres ${CMAKE_DL_LIBS})
  target_compile_definitions(adaptune_design
                             PRIVATE ADAPTUNE_SOLVERS_MODULE_NAME="$<TARGET_FILE_NAME:adaptune_solvers>")
  # Every program linking adaptune_design (adaptune, the tests, adaptune-bench) finds the module
  # through its RUNPATH, whatever the current directory, and is built after it. There are no
  # install rules; an install would put the module in e.g. lib/adaptune and give the programs an
  # INSTALL_RPATH of $ORIGIN/../lib/adaptune instead of this build-tree path.
  target_link_options(adaptune_design INTERFACE
                      "LINKER:-rpath,$<TARGET_FILE_DIR:adaptune_solvers>")
  add_dependencies(adaptune_design adaptune_solvers)
endif()
