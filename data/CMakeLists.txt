# data/: logged runs and configuration files in and out (CSV, MATLAB .mat, YAML).
file(GLOB ADAPTUNE_DATA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(adaptune_data STATIC ${ADAPTUNE_DATA_SOURCES})
target_include_directories(adaptune_data PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(adaptune_data PUBLIC adaptune_models yaml-cpp nlohmann_json::nlohmann_json
                      PkgConfig::MATIO)
