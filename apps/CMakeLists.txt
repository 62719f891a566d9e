file(GLOB sloshdock_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sloshdock/*.cc)
# The RL commands (train, eval-policy) need sloshdock::rl, which exists only when
# SLOSHDOCK_WITH_TORCH is ON; without it they are left out and not registered.
set(sloshdock_cli_rl_sources ${CMAKE_CURRENT_SOURCE_DIR}/sloshdock/train_command.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/sloshdock/eval_policy_command.cc)
if(NOT TARGET sloshdock::rl)
  list(REMOVE_ITEM sloshdock_cli_sources ${sloshdock_cli_rl_sources})
endif()
add_executable(sloshdock ${sloshdock_cli_sources})
# The commands are front-ends of the evaluation library (src/sloshdock/eval/), which brings the
# RL layer (and SLOSHDOCK_HAVE_RL) when the build has it.
target_link_libraries(sloshdock PRIVATE sloshdock::eval sloshdock::tasks sloshdock::cfd CLI11::CLI11
  nlohmann_json::nlohmann_json fmt::fmt)
if(TARGET sloshdock::rl)
  # Links torch through the rl library; no torch headers are included in apps/.
  target_link_libraries(sloshdock PRIVATE sloshdock::rl)
  target_compile_definitions(sloshdock PRIVATE SLOSHDOCK_HAVE_RL=1)
endif()
