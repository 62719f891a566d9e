# Every .cc under rl/ belongs to the library (globbed so that new files need no edit here).
# Only this library includes torch headers: one such translation unit takes 5 to 10 s to
# compile, so the public headers of rl/ are torch-free. The sources include torch's narrow
# headers (<torch/types.h> for tensors and their functions, <torch/utils.h> for the guards and
# seeds, the serialize, optim and nn headers where needed), not <torch/torch.h>, which costs
# about 6 s more per translation unit.
file(GLOB_RECURSE sloshdock_rl_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(sloshdock_rl ${sloshdock_rl_sources})
add_library(sloshdock::rl ALIAS sloshdock_rl)
target_link_libraries(sloshdock_rl PUBLIC sloshdock::tasks PRIVATE ${TORCH_LIBRARIES}
  nlohmann_json::nlohmann_json fmt::fmt)
# Torch's own flags (include paths, ABI definition) for this library and its tests only.
target_include_directories(sloshdock_rl SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
