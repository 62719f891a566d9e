# One test program per folder, mirroring src/sloshdock/<folder> (and apps/); every *_test.cc in
# the folder is part of it (globbed so that new tests need no edit here).
# Files named *_long_test.cc (slow checks: long training, 1000-run Monte Carlo) go into a second
# program whose tests carry the label "long", which scripts/test skips unless asked; with
# SLOSHDOCK_BUILD_LONG_TESTS=OFF (scripts/test's CI run) those programs are not built at all.
function(sloshdock_test_program target label)
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE ${SLOSHDOCK_TEST_LIBRARIES} GTest::gtest GTest::gtest_main
    GTest::gmock)
  target_compile_definitions(${target} PRIVATE
    SLOSHDOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SLOSHDOCK_CLI_PATH="$<TARGET_FILE:sloshdock>")
  if(SLOSHDOCK_WITH_MPI)
    target_compile_definitions(${target} PRIVATE SLOSHDOCK_TEST_MPIRUN="${MPIEXEC_EXECUTABLE}")
  endif()
  # Tests of the RL layer's commands and methods skip themselves without it (cli_test_support.h).
  if(SLOSHDOCK_WITH_TORCH)
    target_compile_definitions(${target} PRIVATE SLOSHDOCK_TEST_HAVE_RL=1)
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
endfunction()

function(sloshdock_folder_tests folder)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  file(GLOB_RECURSE long_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_long_test.cc)
  if(long_sources)
    list(REMOVE_ITEM sources ${long_sources})
  endif()
  # The train and eval-policy commands exist only in builds with the torch-based RL layer
  # (shipped_models_test flies only the MPC-only docking episodes without it).
  if(NOT SLOSHDOCK_WITH_TORCH)
    list(FILTER sources EXCLUDE REGEX "(train_command|eval_policy_command)_test\\.cc$")
  endif()
  get_filename_component(name ${folder} NAME)
  set(SLOSHDOCK_TEST_LIBRARIES ${ARGN})
  if(sources)
    sloshdock_test_program(sloshdock_${name}_tests ${name} ${sources})
  endif()
  if(long_sources AND SLOSHDOCK_BUILD_LONG_TESTS)
    sloshdock_test_program(sloshdock_${name}_long_tests long ${long_sources})
  endif()
endfunction()

sloshdock_folder_tests(sloshdock/common sloshdock::common)
sloshdock_folder_tests(sloshdock/math sloshdock::math)
sloshdock_folder_tests(sloshdock/dynamics sloshdock::dynamics)
sloshdock_folder_tests(sloshdock/cfd sloshdock::cfd)
sloshdock_folder_tests(sloshdock/fdir sloshdock::fdir)
# The closed-loop MPC tests fly the docking episode of tasks/.
sloshdock_folder_tests(sloshdock/mpc sloshdock::mpc sloshdock::tasks)
sloshdock_folder_tests(sloshdock/tasks sloshdock::tasks)
if(SLOSHDOCK_WITH_TORCH)
  # The rl tests reach into the library's torch-based internals.
  sloshdock_folder_tests(sloshdock/rl sloshdock::rl ${TORCH_LIBRARIES})
endif()
sloshdock_folder_tests(sloshdock/eval sloshdock::eval)
# The CLI, run as a program (tests/apps mirrors apps/).
sloshdock_folder_tests(apps sloshdock::common)
foreach(program sloshdock_apps_tests sloshdock_apps_long_tests)
  if(TARGET ${program})
    add_dependencies(${program} sloshdock)
  endif()
endforeach()

# The shipped episodes again under the kernel choices of other x86-64 processors
# (docs/reproducibility.md): OpenBLAS forced to three kernel families any AVX2 machine
# runs, and glibc's libm denied its AVX2 and FMA variants. Each must reproduce the recorded
# episodes to the same 1e-6 bound as the run with the processor's own choice.
if(TARGET sloshdock_apps_tests AND SLOSHDOCK_WITH_TORCH)
  foreach(setting "OPENBLAS_CORETYPE=Prescott" "OPENBLAS_CORETYPE=Sandybridge" "OPENBLAS_CORETYPE=Haswell"
                  "GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA")
    string(REGEX REPLACE "[^A-Za-z0-9]+" "_" suffix "${setting}")
    set(name "ShippedModels.RecordedEpisodesAreReproduced.${suffix}")
    add_test(NAME ${name} COMMAND sloshdock_apps_tests --gtest_filter=ShippedModels.RecordedEpisodesAreReproduced)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${setting}" LABELS apps)
  endforeach()
endif()

# The Python module's tests (tests/python, pytest with Debian's /usr/bin/python3), with their C++
# reference: task_rollout_reference flies a task through the C++ interface for the bit-for-bit
# comparison. scripts/test runs them after the C++ tests (ctest -L python here).
if(SLOSHDOCK_WITH_PYTHON)
  add_executable(task_rollout_reference python/task_rollout_reference.cc)
  target_link_libraries(task_rollout_reference PRIVATE sloshdock::tasks)
  add_test(NAME python.pytest COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
           ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES LABELS python TIMEOUT 1500
    ENVIRONMENT "SLOSHDOCK_BUILD_DIR=${CMAKE_BINARY_DIR}")
endif()

# The documentation's example commands (README.md and docs/*.md; tests/docs/run_doc_commands.py:
# every one that runs in under a minute, the others marked skip with their reason) and the
# README's headline table against results/table_v_1000.md (tools/readme_headline --check).
# Label docs: not excluded by scripts/test's ctest -LE 'long|python', so CI runs them.
# The pages document the full build: without the RL layer their train, eval-policy, stabilize and
# policy commands do not exist, so the commands are run only in builds that have it.
if(SLOSHDOCK_WITH_TORCH)
  add_test(NAME docs.commands COMMAND /usr/bin/python3
           ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_doc_commands.py --build-dir ${CMAKE_BINARY_DIR})
  set_tests_properties(docs.commands PROPERTIES LABELS docs TIMEOUT 900)
endif()
add_test(NAME docs.headline
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/readme_headline --check)
set_tests_properties(docs.headline PROPERTIES LABELS docs TIMEOUT 60)
# Every tracked file cites only what the repository holds: no developers' documents from beside
# the checkout, every named Markdown file present, every docs/physics.md section and
# docs/design.md rule cited present, and the links of README.md, docs/, results/, models/ and
# configs/ pages resolving (tests/docs/check_citations.py).
add_test(NAME docs.citations
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_citations.py)
set_tests_properties(docs.citations PROPERTIES LABELS docs TIMEOUT 60)
