add_library(sloshdock_math INTERFACE)
add_library(sloshdock::math ALIAS sloshdock_math)
target_link_libraries(sloshdock_math INTERFACE sloshdock::common Eigen3::Eigen)
