# models/: plants, friction, actuators, sensors, trajectories, controllers, closed-loop simulator.
# Depends on Eigen (and header-only Boost.Odeint for the adaptive integrator) only.
file(GLOB ADAPTUNE_MODELS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(adaptune_models STATIC ${ADAPTUNE_MODELS_SOURCES})
target_include_directories(adaptune_models PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(adaptune_models PUBLIC Eigen3::Eigen Boost::headers)
