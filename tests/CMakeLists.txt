# One test program per folder, mirroring src/sloshdock/<folder> (and apps/); every *_test.cc in
# the folder is part of it (globbed so that new tests need no edit here).
function(sloshdock_folder_tests folder)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  if(NOT sources)
    return()
  endif()
  get_filename_component(name ${folder} NAME)
  set(target sloshdock_${name}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${target} PRIVATE
    SLOSHDOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SLOSHDOCK_CLI_PATH="$<TARGET_FILE:sloshdock>")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

sloshdock_folder_tests(sloshdock/common sloshdock::common)
sloshdock_folder_tests(sloshdock/math sloshdock::math)
sloshdock_folder_tests(sloshdock/dynamics sloshdock::dynamics)
sloshdock_folder_tests(sloshdock/mpc sloshdock::mpc)
# The CLI, run as a program (tests/apps mirrors apps/).
sloshdock_folder_tests(apps sloshdock::common)
if(TARGET sloshdock_apps_tests)
  add_dependencies(sloshdock_apps_tests sloshdock)
endif()
