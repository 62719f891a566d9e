# Every .cc under rl/ belongs to the library (globbed so that new files need no edit here).
# Only this library includes torch headers: one such translation unit takes about 30 s to
# compile, so the public headers of rl/ are torch-free.
file(GLOB_RECURSE sloshdock_rl_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(sloshdock_rl ${sloshdock_rl_sources})
add_library(sloshdock::rl ALIAS sloshdock_rl)
target_link_libraries(sloshdock_rl PUBLIC sloshdock::tasks PRIVATE ${TORCH_LIBRARIES}
  nlohmann_json::nlohmann_json fmt::fmt)
# Torch's own flags (include paths, ABI definition) for this library and its tests only.
target_include_directories(sloshdock_rl SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
