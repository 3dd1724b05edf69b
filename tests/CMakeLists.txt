include(GoogleTest)

add_executable(handar_tests
  core/params_test.cc
  vision/fingertips_test.cc)
target_link_libraries(handar_tests PRIVATE handar_app handar_synth GTest::gtest GTest::gtest_main)
target_compile_definitions(handar_tests PRIVATE HANDAR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(handar_tests DISCOVERY_TIMEOUT 60)
