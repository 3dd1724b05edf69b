# What the CLI tests share (support/cli_test.h): running the built binary, temp folders.
add_library(handar_cli_test_support STATIC cli_test.cc)
target_include_directories(handar_cli_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(handar_cli_test_support PUBLIC GTest::gtest nlohmann_json::nlohmann_json)
target_compile_definitions(handar_cli_test_support PRIVATE HANDAR_BINARY="$<TARGET_FILE:handar>")
add_dependencies(handar_cli_test_support handar)
