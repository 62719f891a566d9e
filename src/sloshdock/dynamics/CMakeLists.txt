# Every .cc under dynamics/ belongs to the library (globbed so that new files need no edit here).
file(GLOB_RECURSE sloshdock_dynamics_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
sloshdock_embed_text(${CMAKE_CURRENT_BINARY_DIR}/sphere_pendulum_table_data.cc
  kSpherePendulumFirstModeCsv ${PROJECT_SOURCE_DIR}/configs/reference/sphere_pendulum_first_mode.csv)
sloshdock_embed_text(${CMAKE_CURRENT_BINARY_DIR}/cfd_calibrated_slosh_table_data.cc
  kCfdCalibratedSloshCsv ${PROJECT_SOURCE_DIR}/configs/reference/cfd_calibrated_slosh_table.csv)
add_library(sloshdock_dynamics ${sloshdock_dynamics_sources}
  ${CMAKE_CURRENT_BINARY_DIR}/sphere_pendulum_table_data.cc
  ${CMAKE_CURRENT_BINARY_DIR}/cfd_calibrated_slosh_table_data.cc)
add_library(sloshdock::dynamics ALIAS sloshdock_dynamics)
target_link_libraries(sloshdock_dynamics PUBLIC sloshdock::math sloshdock::common)
