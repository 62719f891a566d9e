# libFuzzer targets (SLOSHDOCK_FUZZ, clang only; docs/fuzzing.md, scripts/fuzz): one program per
# reader of outside input, fuzz_<reader>, each with its seed corpus in corpus/<target>/ and the
# inputs of its past findings in regressions/<target>/. The libraries are instrumented by the
# root CMakeLists.txt (-fsanitize=fuzzer-no-link); here the targets link libFuzzer's runtime.
#
# Torch-free: the RL readers (args files, policy metadata) are compiled in from their torch-free
# sources of src/sloshdock/rl/, so every target exists with SLOSHDOCK_WITH_TORCH=OFF.
set(sloshdock_fuzz_rl_sources
  ${PROJECT_SOURCE_DIR}/src/sloshdock/rl/io/args_fields.cc
  ${PROJECT_SOURCE_DIR}/src/sloshdock/rl/nets/mlp_evaluator.cc
  ${PROJECT_SOURCE_DIR}/src/sloshdock/rl/io/policy_metadata.cc
  ${PROJECT_SOURCE_DIR}/src/sloshdock/rl/nets/running_normalizer.cc)

# The CLI's command sources without main() (and without the RL commands when there is no RL
# layer, as apps/CMakeLists.txt leaves them out).
file(GLOB sloshdock_fuzz_cli_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/sloshdock/*.cc)
list(REMOVE_ITEM sloshdock_fuzz_cli_sources ${PROJECT_SOURCE_DIR}/apps/sloshdock/main.cc)
if(NOT TARGET sloshdock::rl)
  list(REMOVE_ITEM sloshdock_fuzz_cli_sources ${PROJECT_SOURCE_DIR}/apps/sloshdock/train_command.cc
    ${PROJECT_SOURCE_DIR}/apps/sloshdock/eval_policy_command.cc)
endif()

set(SLOSHDOCK_FUZZ_TARGETS "")
function(sloshdock_fuzz_target name)
  add_executable(${name} ${name}.cc ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE sloshdock::eval sloshdock::tasks sloshdock::cfd
    nlohmann_json::nlohmann_json fmt::fmt)
  set(SLOSHDOCK_FUZZ_TARGETS ${SLOSHDOCK_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()

sloshdock_fuzz_target(fuzz_task_config)
sloshdock_fuzz_target(fuzz_command_config)
sloshdock_fuzz_target(fuzz_eval_state)
sloshdock_fuzz_target(fuzz_slosh_table)
sloshdock_fuzz_target(fuzz_replay_history)
# The RL readers: the rl library when it is built (their sources are in it), otherwise their
# torch-free sources, compiled once for both targets.
if(TARGET sloshdock::rl)
  set(rl_readers_library sloshdock::rl)
else()
  add_library(sloshdock_fuzz_rl_readers STATIC ${sloshdock_fuzz_rl_sources})
  target_link_libraries(sloshdock_fuzz_rl_readers PUBLIC sloshdock::tasks PRIVATE
    nlohmann_json::nlohmann_json fmt::fmt)
  set(rl_readers_library sloshdock_fuzz_rl_readers)
endif()
foreach(name fuzz_rl_args fuzz_policy_metadata)
  sloshdock_fuzz_target(${name})
  target_link_libraries(${name} PRIVATE ${rl_readers_library})
endforeach()
sloshdock_fuzz_target(fuzz_cli ${sloshdock_fuzz_cli_sources})
target_include_directories(fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/apps/sloshdock)
target_link_libraries(fuzz_cli PRIVATE CLI11::CLI11)
if(TARGET sloshdock::rl)
  target_link_libraries(fuzz_cli PRIVATE sloshdock::rl)
  target_compile_definitions(fuzz_cli PRIVATE SLOSHDOCK_HAVE_RL=1)
endif()

# `cmake --build DIR --target fuzz` builds every target.
add_custom_target(fuzz DEPENDS ${SLOSHDOCK_FUZZ_TARGETS})
