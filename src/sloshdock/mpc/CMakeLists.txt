# Every .cc under mpc/ belongs to the library (globbed so that new files need no edit here).
file(GLOB_RECURSE sloshdock_mpc_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(sloshdock_mpc ${sloshdock_mpc_sources})
add_library(sloshdock::mpc ALIAS sloshdock_mpc)
target_link_libraries(sloshdock_mpc PUBLIC sloshdock::dynamics sloshdock::fdir PkgConfig::IPOPT)
