file(GLOB sloshdock_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sloshdock/*.cc)
# The RL commands (train, eval-policy) need sloshdock::rl, which exists only when
# SLOSHDOCK_WITH_TORCH is ON; without it they are left out and not registered.
set(sloshdock_cli_rl_sources ${CMAKE_CURRENT_SOURCE_DIR}/sloshdock/train_command.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/sloshdock/eval_policy_command.cc)
if(NOT TARGET sloshdock::rl)
  list(REMOVE_ITEM sloshdock_cli_sources ${sloshdock_cli_rl_sources})
endif()
# The default MPC-only docking config, built in so that `dock` and `plan` work from any folder.
sloshdock_embed_text(${CMAKE_CURRENT_BINARY_DIR}/default_mpc_docking_yaml.cc
  kDefaultMpcDockingYaml ${PROJECT_SOURCE_DIR}/configs/mpc_docking.yaml)
add_executable(sloshdock ${sloshdock_cli_sources} ${CMAKE_CURRENT_BINARY_DIR}/default_mpc_docking_yaml.cc)
target_link_libraries(sloshdock PRIVATE sloshdock::tasks sloshdock::cfd CLI11::CLI11 nlohmann_json::nlohmann_json
  fmt::fmt)
if(TARGET sloshdock::rl)
  # Links torch through the rl library; no torch headers are included in apps/.
  target_link_libraries(sloshdock PRIVATE sloshdock::rl)
  target_compile_definitions(sloshdock PRIVATE SLOSHDOCK_HAVE_RL=1)
endif()
if(SLOSHDOCK_WITH_MPI)
  # `mpirun -np K sloshdock eval ...` spreads the episodes over the ranks (process_group.h).
  target_link_libraries(sloshdock PRIVATE MPI::MPI_CXX)
  target_compile_definitions(sloshdock PRIVATE SLOSHDOCK_HAVE_MPI=1)
endif()
