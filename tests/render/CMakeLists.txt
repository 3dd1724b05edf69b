# The renderer's tests: OSMesa off-screen everywhere, plus one GLFW window test that
# ctest runs under xvfb-run (a virtual X display).
add_executable(handar_render_tests
  camera_test.cc
  glfw_window_test.cc
  gltf_model_test.cc
  material_test.cc
  model_pose_test.cc
  occlusion_test.cc
  renderer_test.cc
  test_scenes.cc)
target_link_libraries(handar_render_tests PRIVATE handar_render handar_models GTest::gtest
  GTest::gtest_main)
gtest_discover_tests(handar_render_tests DISCOVERY_TIMEOUT 60)

# The window backend, on a virtual display: HANDAR_REQUIRE_DISPLAY makes a missing
# display a failure instead of a skip.
add_test(NAME render_glfw_window_under_xvfb
  COMMAND xvfb-run -a -s "-screen 0 800x600x24"
          $<TARGET_FILE:handar_render_tests> --gtest_filter=GlfwWindow.*)
set_tests_properties(render_glfw_window_under_xvfb PROPERTIES
  ENVIRONMENT "${HANDAR_WINDOW_TEST_ENV}" TIMEOUT 120)

# The headless render regression against render_snapshots/*.png.
add_test(NAME render_snapshots
  COMMAND handar render-snapshots --report ${CMAKE_BINARY_DIR}/render_snapshots_report)
set_tests_properties(render_snapshots PROPERTIES TIMEOUT 300)
