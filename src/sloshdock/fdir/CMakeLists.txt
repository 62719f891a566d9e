# Every .cc under fdir/ belongs to the library (globbed so that new files need no edit here).
file(GLOB_RECURSE sloshdock_fdir_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(sloshdock_fdir ${sloshdock_fdir_sources})
add_library(sloshdock::fdir ALIAS sloshdock_fdir)
target_link_libraries(sloshdock_fdir PUBLIC sloshdock::dynamics)
