# Synthetic scenes: the pose library and hand frame, ground-truth consistency, the
# `handar synth` command, and the foundation's detector and tracker measured on scenes.
add_executable(handar_synth_tests
  hand_pose_test.cc
  scene_generator_test.cc
  synth_cli_test.cc
  eval_hands_cli_test.cc
  eval_occlusion_cli_test.cc
  hand_composite_test.cc
  foundation_on_synth_test.cc
  hand_map_on_synth_test.cc
  hand_model_on_synth_test.cc)
target_link_libraries(handar_synth_tests PRIVATE handar_app handar_cli_test_support handar_hand_model_fit GTest::gtest
  GTest::gtest_main)
target_compile_definitions(handar_synth_tests PRIVATE HANDAR_BINARY="$<TARGET_FILE:handar>")
add_dependencies(handar_synth_tests handar)
gtest_discover_tests(handar_synth_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
