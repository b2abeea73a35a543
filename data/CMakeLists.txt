# data/: logged runs and configuration files in and out (CSV, MATLAB .mat, YAML).
file(GLOB ADAPTUNE_DATA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(adaptune_data STATIC ${ADAPTUNE_DATA_SOURCES})
target_include_directories(adaptune_data PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${ADAPTUNE_INSTALL_INCLUDEDIR}>)
set_target_properties(adaptune_data PROPERTIES EXPORT_NAME data)
target_link_libraries(adaptune_data PUBLIC adaptune_models yaml-cpp nlohmann_json::nlohmann_json
                      PRIVATE ZLIB::ZLIB urdfdom::urdfdom_model ${CMAKE_DL_LIBS})

# matio serves MAT 4 and MAT 7.3 files and is loaded with dlopen on first use (data/mat.h): only
# its header is used at build time, and its soname is looked up here.
target_include_directories(adaptune_data PRIVATE ${MATIO_INCLUDE_DIRS})
find_library(ADAPTUNE_MATIO_LIBRARY NAMES matio HINTS ${MATIO_LIBRARY_DIRS} REQUIRED)
file(REAL_PATH "${ADAPTUNE_MATIO_LIBRARY}" _matio_real)
get_filename_component(_matio_file "${_matio_real}" NAME)
if(_matio_file MATCHES "^(libmatio\\.so\\.[0-9]+)")
  set(ADAPTUNE_MATIO_SONAME "${CMAKE_MATCH_1}")
else()
  set(ADAPTUNE_MATIO_SONAME "libmatio.so")
endif()
message(STATUS "matio is loaded at run time as ${ADAPTUNE_MATIO_SONAME}")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/matio_backend.cc PROPERTIES
                            COMPILE_DEFINITIONS "ADAPTUNE_MATIO_SONAME=\"${ADAPTUNE_MATIO_SONAME}\"")

# OpenSSL's SHA-256 (hardware-accelerated) for the input hashes when installed; otherwise the
# portable implementation in sha256.cc.
find_package(OpenSSL QUIET)
if(OpenSSL_FOUND)
  target_link_libraries(adaptune_data PRIVATE OpenSSL::Crypto)
  target_compile_definitions(adaptune_data PRIVATE ADAPTUNE_HAVE_OPENSSL=1)
endif()
# For the package config (scripts/cmake/install.cmake): a static adaptune_data needs OpenSSL at
# link time.
set(ADAPTUNE_HAVE_OPENSSL ${OpenSSL_FOUND} PARENT_SCOPE)

# URDF robot descriptions (data/urdf_chain.cc, declared in data/serial_chain_io.h) live in their
# own library so that programs that do not read URDF do not load urdfdom,
# console_bridge and tinyxml at start-up (the link line has no --as-needed; docs/benchmarks.md).
# The urdfdom headers stay private to it.
# The URDF loader is part of adaptune_data (simulate configs name a URDF as plant.chain);
# adaptune_data_urdf stays as an interface target for the consumers that link it by name.
add_library(adaptune_data_urdf INTERFACE)
set_target_properties(adaptune_data_urdf PROPERTIES EXPORT_NAME data_urdf)
target_link_libraries(adaptune_data_urdf INTERFACE adaptune_data)

# Figures drawn with PLplot (data/plot/plot_writer.h) and the HTML report: an output layer that
# only the command line links, so that PLplot stays out of models/, identify/ and design/ (which
# assemble figures as plain data, data/figure.h).
add_library(adaptune_plot STATIC ${CMAKE_CURRENT_SOURCE_DIR}/plot/plot_writer.cc
                                 ${CMAKE_CURRENT_SOURCE_DIR}/plot/html_report.cc)
target_link_libraries(adaptune_plot PUBLIC adaptune_data PRIVATE PkgConfig::PLPLOT)
