# The evaluation library: docking and planar methods behind one interface, the Monte Carlo
# engine of `eval` (threads, MPI ranks, resumable state) and the shipped data paths. Called by
# the CLI (apps/sloshdock) and the Python module (python/). Every .cc under eval/ belongs to it.
file(GLOB_RECURSE sloshdock_eval_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
# The default MPC-only docking config, built in so that `dock` and `plan` work from any folder.
sloshdock_embed_text(${CMAKE_CURRENT_BINARY_DIR}/default_mpc_docking_yaml.cc
  kDefaultMpcDockingYaml ${PROJECT_SOURCE_DIR}/configs/mpc_docking.yaml)
add_library(sloshdock_eval ${sloshdock_eval_sources} ${CMAKE_CURRENT_BINARY_DIR}/default_mpc_docking_yaml.cc)
add_library(sloshdock::eval ALIAS sloshdock_eval)
# The records carry the thruster fault detector's report (fdir/).
target_link_libraries(sloshdock_eval PUBLIC sloshdock::tasks sloshdock::fdir nlohmann_json::nlohmann_json fmt::fmt)
if(TARGET sloshdock::rl)
  # The trained-policy methods (planar_runs.h, policy_pool.h) exist only with the RL layer; no
  # torch headers are included here (rl/'s public headers are torch-free).
  target_link_libraries(sloshdock_eval PUBLIC sloshdock::rl)
  target_compile_definitions(sloshdock_eval PUBLIC SLOSHDOCK_HAVE_RL=1)
endif()
if(SLOSHDOCK_WITH_MPI)
  # `mpirun -np K sloshdock eval ...` spreads the episodes over the ranks (process_group.h).
  target_link_libraries(sloshdock_eval PRIVATE MPI::MPI_CXX)
  target_compile_definitions(sloshdock_eval PRIVATE SLOSHDOCK_HAVE_MPI=1)
endif()
