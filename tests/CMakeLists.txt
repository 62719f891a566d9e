# One test program per library folder, mirroring src/sloshdock/<folder>; every *_test.cc in the
# folder is part of it (globbed so that new tests need no edit here).
function(sloshdock_folder_tests folder)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/sloshdock/${folder}/*_test.cc)
  if(NOT sources)
    return()
  endif()
  set(target sloshdock_${folder}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${target} PRIVATE
    SLOSHDOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SLOSHDOCK_CLI_PATH="$<TARGET_FILE:sloshdock>")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${folder})
endfunction()

sloshdock_folder_tests(common sloshdock::common)
sloshdock_folder_tests(math sloshdock::math)
sloshdock_folder_tests(dynamics sloshdock::dynamics)
sloshdock_folder_tests(apps sloshdock::dynamics)
