# io/: everything that touches bytes. May include engine/, never jobs/.
mv_add_room(mv_io_motion io/motion mv_engine_skeleton TBB::tbb)
mv_add_room(mv_io_archive io/archive mv_io_motion mv_engine hdf5::hdf5 OpenSSL::Crypto)
mv_add_room(mv_io_labels io/labels mv_io_motion)


# Configs: YAML parsing and validation; the built-in skeleton profiles are embedded.
file(GLOB profile_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/profiles/*.yaml)
set(embedded_profiles ${CMAKE_CURRENT_BINARY_DIR}/builtin_profiles.cpp)
add_custom_command(OUTPUT ${embedded_profiles}
  COMMAND ${CMAKE_COMMAND} -DPROFILE_DIR=${PROJECT_SOURCE_DIR}/configs/profiles -DOUTPUT=${embedded_profiles}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_profiles.cmake
  DEPENDS ${profile_files} ${PROJECT_SOURCE_DIR}/cmake/embed_profiles.cmake
  COMMENT "Embedding skeleton profiles")
mv_add_room(mv_io_config io/config mv_io_motion mv_engine yaml-cpp)
target_sources(mv_io_config PRIVATE ${embedded_profiles})

# The HTML/SVG report; its stylesheet and player script are embedded like the profiles.
file(GLOB report_assets CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/io/report/assets/*)
set(embedded_report_assets ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp)
add_custom_command(OUTPUT ${embedded_report_assets}
  COMMAND ${CMAKE_COMMAND} -DASSET_DIR=${PROJECT_SOURCE_DIR}/io/report/assets -DOUTPUT=${embedded_report_assets}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_report_assets.cmake
  DEPENDS ${report_assets} ${PROJECT_SOURCE_DIR}/cmake/embed_report_assets.cmake
  COMMENT "Embedding report assets")
mv_add_room(mv_io_report io/report mv_engine fmt::fmt nlohmann_json::nlohmann_json)
target_sources(mv_io_report PRIVATE ${embedded_report_assets})

add_library(mv_io INTERFACE)
target_link_libraries(mv_io INTERFACE mv_io_motion mv_io_archive mv_io_config mv_io_labels mv_io_report)
