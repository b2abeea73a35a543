# identify/: fitting plant parameters to logged runs (Ceres). Sources arrive with the
# identification work; until then this folder builds nothing.
file(GLOB ADAPTUNE_IDENTIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(ADAPTUNE_IDENTIFY_SOURCES)
  add_library(adaptune_identify STATIC ${ADAPTUNE_IDENTIFY_SOURCES})
  target_include_directories(adaptune_identify PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(adaptune_identify PUBLIC adaptune_data Ceres::ceres)
endif()
