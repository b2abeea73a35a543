# identify/: fitting plant parameters to logged runs (Ceres): preprocessing, IDIM, output error.
file(GLOB ADAPTUNE_IDENTIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(ADAPTUNE_IDENTIFY_SOURCES)
  add_library(adaptune_identify STATIC ${ADAPTUNE_IDENTIFY_SOURCES})
  target_include_directories(adaptune_identify PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                             $<INSTALL_INTERFACE:${ADAPTUNE_INSTALL_INCLUDEDIR}>)
  set_target_properties(adaptune_identify PROPERTIES EXPORT_NAME identify)
  target_link_libraries(adaptune_identify PUBLIC adaptune_data adaptune_data_urdf Ceres::ceres)
endif()
