include(GoogleTest)

add_executable(handar_tests
  app/cli_test.cc
  app/pose_cli_test.cc
  core/params_test.cc
  vision/fingertip_tracker_test.cc
  vision/fingertips_test.cc
  vision/sign_digits_test.cc
  vision/skin_segmenter_test.cc
  gesture/gesture_test.cc
  vision/camera_calibration_test.cc
  vision/hand_model_test.cc
  vision/hand_pose_test.cc
  vision/hand_calibration_test.cc
  io/thermal_sequence_test.cc
  thermal/thermal_sim_test.cc
  thermal/touch_detector_test.cc
  app/thermal_cli_test.cc
  vision/square_morphology_test.cc)
target_link_libraries(handar_tests PRIVATE handar_app handar_synth GTest::gtest GTest::gtest_main)
target_compile_definitions(handar_tests PRIVATE
  HANDAR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  # The CLI tests run the built binary.
  HANDAR_BINARY="$<TARGET_FILE:handar>")
add_dependencies(handar_tests handar)
gtest_discover_tests(handar_tests DISCOVERY_TIMEOUT 60)
add_subdirectory(render)
add_subdirectory(io)
add_subdirectory(synth)
add_subdirectory(alloc)
add_subdirectory(fuzz)
add_subdirectory(bad_input)
