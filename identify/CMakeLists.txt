# identify/: fitting plant parameters to logged runs (Ceres): preprocessing, IDIM, output error.
file(GLOB ADAPTUNE_IDENTIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(ADAPTUNE_IDENTIFY_SOURCES)
  add_library(adaptune_identify STATIC ${ADAPTUNE_IDENTIFY_SOURCES})
  target_include_directories(adaptune_identify PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                             $<INSTALL_INTERFACE:${ADAPTUNE_INSTALL_INCLUDEDIR}>)
  set_target_properties(adaptune_identify PROPERTIES EXPORT_NAME identify)
  target_link_libraries(adaptune_identify PUBLIC adaptune_data adaptune_data_urdf Ceres::ceres)
  # The compile-time check that Eigen's settings are libceres' (scripts/cmake/eigen_abi.cmake).
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/ceres_eigen_abi.cc PROPERTIES
                              COMPILE_DEFINITIONS "${ADAPTUNE_CERES_EIGEN_CHECK_DEFINITIONS}")
endif()
