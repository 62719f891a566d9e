add_library(sloshdock_common error.cc config_node.cc content_hash.cc file_io.cc portable_math.cc rng.cc)
add_library(sloshdock::common ALIAS sloshdock_common)
target_include_directories(sloshdock_common PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sloshdock_common PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
