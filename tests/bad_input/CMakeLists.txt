# The bad-input suite: `handar` subcommands on broken inputs, one table of cases.
add_executable(handar_bad_input_tests bad_input_test.cc)
target_link_libraries(handar_bad_input_tests PRIVATE handar_cli_test_support ${OpenCV_LIBS} GTest::gtest
  GTest::gtest_main)
target_compile_definitions(handar_bad_input_tests PRIVATE
  HANDAR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data"
  HANDAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  HANDAR_BINARY="$<TARGET_FILE:handar>")
add_dependencies(handar_bad_input_tests handar)
gtest_discover_tests(handar_bad_input_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
