include(GoogleTest)
add_subdirectory(support)

# Environment of the tests that open a GLFW window on xvfb. Under the sanitizer build
# (make test-asan) leak checking is off for them: the GL driver that GLX loads leaks
# and is unloaded before LeakSanitizer runs, so its reports name no module a
# suppression could match (a bare GLFW program leaks the same way); address and UB
# errors are still caught.
set(HANDAR_WINDOW_TEST_ENV "HANDAR_REQUIRE_DISPLAY=1")
if(CMAKE_CXX_FLAGS MATCHES "sanitize=[a-z,]*address")
  file(READ ${CMAKE_SOURCE_DIR}/.sanitizers/asan_options asan_options)
  string(STRIP "${asan_options}" asan_options)
  list(APPEND HANDAR_WINDOW_TEST_ENV "ASAN_OPTIONS=${asan_options}:detect_leaks=0")
endif()
# A sanitizer report fails a test even where the test passes on its output.
set(HANDAR_SANITIZER_REPORT "ERROR: [A-Za-z]+Sanitizer|runtime error:")

add_executable(handar_tests
  app/cli_test.cc
  app/pose_cli_test.cc
  core/params_test.cc
  vision/fingertip_tracker_test.cc
  vision/fingertips_test.cc
  vision/sign_digits_test.cc
  vision/skin_segmenter_test.cc
  vision/edge_cut_test.cc
  vision/still_background_test.cc
  vision/faces_test.cc
  gesture/gesture_test.cc
  gesture/record_cli_test.cc
  vision/camera_calibration_test.cc
  vision/hand_model_test.cc
  vision/hand_pose_test.cc
  vision/planar_pose_test.cc
  vision/pose_filter_test.cc
  vision/hand_calibration_test.cc
  io/thermal_sequence_test.cc
  thermal/thermal_sim_test.cc
  thermal/touch_detector_test.cc
  thermal/box_blur_test.cc
  app/thermal_cli_test.cc
  thermal/widget_layout_test.cc
  thermal/surface_mapping_test.cc
  thermal/touch_bad_input_test.cc
  app/surface_cli_test.cc
  app/command_mapper_test.cc
  app/hand_occluder_test.cc
  app/pose_line_test.cc
  app/live_cli_test.cc
  vision/square_morphology_test.cc
  app/surface_mesh_test.cc
  app/widget_view_test.cc
  vision/outer_contours_test.cc
  vision/chamfer_distance_test.cc
  vision/upsample_test.cc
  vision/hand_extractor_test.cc
  vision/file_storage_test.cc
  docs/docs_test.cc)
target_link_libraries(handar_tests PRIVATE handar_app handar_bench_cases handar_synth handar_cli_test_support
  GTest::gtest GTest::gtest_main)
target_compile_definitions(handar_tests PRIVATE
  HANDAR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  # The CLI tests run the built binary.
  HANDAR_BINARY="$<TARGET_FILE:handar>"
  HANDAR_SOURCE_ROOT="${CMAKE_SOURCE_DIR}")
# Cli.BenchRunsOnTheShippedDataWithoutError runs `handar bench`, which runs handar-bench.
add_dependencies(handar_tests handar handar-bench)
gtest_discover_tests(handar_tests DISCOVERY_TIMEOUT 60)
add_subdirectory(render)
add_subdirectory(io)
add_subdirectory(synth)
add_subdirectory(contacts)

# The live application in a window on a virtual display: the demo frames read as the
# camera, overlays toggled, a screenshot, the model switched and reset by scripted keys,
# and q after frame 40 ends the run cleanly (the summary line says how it ended).
add_test(NAME run_window_under_xvfb
  COMMAND xvfb-run -a -s "-screen 0 800x600x24"
          $<TARGET_FILE:handar> run --camera ${CMAKE_SOURCE_DIR}/assets/demo/frames
          --intrinsics ${CMAKE_SOURCE_DIR}/assets/demo/intrinsics.yml
          --thermal ${CMAKE_SOURCE_DIR}/assets/demo/thermal
          --widgets ${CMAKE_SOURCE_DIR}/assets/demo/widgets.json
          --script 10:m,15:c,20:n,25:s,30:r,40:q --out ${CMAKE_BINARY_DIR}/run_window_test)
set_tests_properties(run_window_under_xvfb PROPERTIES TIMEOUT 180
  ENVIRONMENT "${HANDAR_WINDOW_TEST_ENV}" FAIL_REGULAR_EXPRESSION "${HANDAR_SANITIZER_REPORT}"
  PASS_REGULAR_EXPRESSION "saved .*screenshot-001.png.*40 frames in [0-9.]+ s \\([0-9.]+ fps\\), quit by key\n")

# The live pipeline with the off-screen render over 500 synthetic frames (no timing
# assertion here; make soak runs 100,000 and reports time and memory).
add_test(NAME live_soak_short COMMAND $<TARGET_FILE:live_soak> --frames 500 --cycle 20)
set_tests_properties(live_soak_short PROPERTIES TIMEOUT 300)

add_subdirectory(alloc)
add_subdirectory(fuzz)
add_subdirectory(bad_input)
