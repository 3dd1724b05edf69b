# The bad-input suite: `handar` subcommands on broken inputs, one table of cases. The
# broken fixtures are written once per ctest run (bad_input_fixtures, FIXTURES_SETUP) into
# one folder every case reads, and removed after the last case.
set(HANDAR_BAD_INPUT_DEFINITIONS
  HANDAR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data"
  HANDAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(handar_bad_input_fixtures make_fixtures.cc fixtures.cc)
target_link_libraries(handar_bad_input_fixtures PRIVATE handar_cli_test_support ${OpenCV_LIBS})
target_compile_definitions(handar_bad_input_fixtures PRIVATE ${HANDAR_BAD_INPUT_DEFINITIONS})

add_executable(handar_bad_input_tests bad_input_test.cc fixtures.cc)
target_link_libraries(handar_bad_input_tests PRIVATE handar_cli_test_support ${OpenCV_LIBS} GTest::gtest
  GTest::gtest_main)
target_compile_definitions(handar_bad_input_tests PRIVATE ${HANDAR_BAD_INPUT_DEFINITIONS}
  HANDAR_BINARY="$<TARGET_FILE:handar>")
add_dependencies(handar_bad_input_tests handar handar_bad_input_fixtures)

set(fixtures_dir ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
add_test(NAME bad_input_fixtures COMMAND handar_bad_input_fixtures ${fixtures_dir})
add_test(NAME bad_input_fixtures_cleanup COMMAND ${CMAKE_COMMAND} -E rm -rf ${fixtures_dir})
set_tests_properties(bad_input_fixtures PROPERTIES FIXTURES_SETUP bad_input)
set_tests_properties(bad_input_fixtures_cleanup PROPERTIES FIXTURES_CLEANUP bad_input)
gtest_discover_tests(handar_bad_input_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED bad_input
             ENVIRONMENT HANDAR_BAD_INPUT_FIXTURES=${fixtures_dir})
