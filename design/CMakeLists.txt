# design/: linearisation and poles, observer design, controller optimisation (NLopt, Ipopt).
# Sources arrive with the poles and design work; until then this folder builds nothing.
file(GLOB ADAPTUNE_DESIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(ADAPTUNE_DESIGN_SOURCES)
  add_library(adaptune_design STATIC ${ADAPTUNE_DESIGN_SOURCES})
  target_include_directories(adaptune_design PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(adaptune_design PUBLIC adaptune_data Ceres::ceres ${NLOPT_LIBRARIES}
                        PkgConfig::IPOPT)
endif()
