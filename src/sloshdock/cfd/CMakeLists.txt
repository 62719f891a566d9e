# Every .cc under cfd/ belongs to the library (globbed so that new files need no edit here).
# OpenFOAM is a run-time dependency only: its programs are run as processes on case files.
file(GLOB_RECURSE sloshdock_cfd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(sloshdock_cfd ${sloshdock_cfd_sources})
add_library(sloshdock::cfd ALIAS sloshdock_cfd)
target_link_libraries(sloshdock_cfd PUBLIC sloshdock::dynamics PRIVATE fmt::fmt)
