# Every .cc under tasks/ belongs to the library (globbed so that new files need no edit here).
file(GLOB_RECURSE sloshdock_tasks_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(sloshdock_tasks ${sloshdock_tasks_sources})
add_library(sloshdock::tasks ALIAS sloshdock_tasks)
find_package(Threads REQUIRED)
target_link_libraries(sloshdock_tasks PUBLIC sloshdock::mpc Threads::Threads)
