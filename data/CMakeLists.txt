# data/: logged runs and configuration files in and out (CSV, MATLAB .mat, YAML).
file(GLOB ADAPTUNE_DATA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(adaptune_data STATIC ${ADAPTUNE_DATA_SOURCES})
target_include_directories(adaptune_data PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(adaptune_data PUBLIC adaptune_models yaml-cpp nlohmann_json::nlohmann_json
                      PkgConfig::MATIO)

# OpenSSL's SHA-256 (hardware-accelerated) for the input hashes when installed; otherwise the
# portable implementation in sha256.cc.
find_package(OpenSSL QUIET)
if(OpenSSL_FOUND)
  target_link_libraries(adaptune_data PRIVATE OpenSSL::Crypto)
  target_compile_definitions(adaptune_data PRIVATE ADAPTUNE_HAVE_OPENSSL=1)
endif()
