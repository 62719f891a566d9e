file(GLOB sloshdock_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sloshdock/*.cc)
add_executable(sloshdock ${sloshdock_cli_sources})
target_link_libraries(sloshdock PRIVATE sloshdock::mpc CLI11::CLI11 nlohmann_json::nlohmann_json
  fmt::fmt)
