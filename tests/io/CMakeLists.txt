# Frame sources: converters, the V4L2 layer against a scripted fake device, the capture
# thread's mailbox, folders and videos, and `handar devices`.
add_executable(handar_io_tests
  devices_cli_test.cc
  fake_v4l2_device.cc
  frame_convert_test.cc
  latest_frame_source_test.cc
  sources_test.cc
  v4l2_query_test.cc
  v4l2_stream_test.cc)
target_link_libraries(handar_io_tests PRIVATE handar_io GTest::gtest GTest::gtest_main)
target_compile_definitions(handar_io_tests PRIVATE HANDAR_BINARY="$<TARGET_FILE:handar>")
add_dependencies(handar_io_tests handar)
gtest_discover_tests(handar_io_tests DISCOVERY_TIMEOUT 60)
