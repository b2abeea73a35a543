# models/: plants, friction, actuators, sensors, trajectories, controllers, closed-loop simulator.
# Depends on Eigen (and header-only Boost.Odeint for the adaptive integrator) only.
file(GLOB ADAPTUNE_MODELS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(adaptune_models STATIC ${ADAPTUNE_MODELS_SOURCES})
target_include_directories(adaptune_models PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${ADAPTUNE_INSTALL_INCLUDEDIR}>)
set_target_properties(adaptune_models PROPERTIES EXPORT_NAME models)
target_link_libraries(adaptune_models PUBLIC Eigen3::Eigen Boost::headers)
# Eigen's alignment settings pinned to those of libceres where the flags would change them
# (scripts/cmake/eigen_abi.cmake; none in an ordinary build).
if(ADAPTUNE_EIGEN_ABI_DEFINITIONS)
  target_compile_definitions(adaptune_models PUBLIC ${ADAPTUNE_EIGEN_ABI_DEFINITIONS})
endif()
