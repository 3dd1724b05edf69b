# Contact maps: ray casting, fusion, warm regions, the pipeline on simulated captures and
# the `contacts` / `synth-contacts` commands.
add_executable(handar_contacts_tests
  contacts_test.cc
  contacts_cli_test.cc)
target_link_libraries(handar_contacts_tests PRIVATE handar_app handar_cli_test_support GTest::gtest
  GTest::gtest_main)
target_compile_definitions(handar_contacts_tests PRIVATE HANDAR_BINARY="$<TARGET_FILE:handar>")
add_dependencies(handar_contacts_tests handar)
gtest_discover_tests(handar_contacts_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
