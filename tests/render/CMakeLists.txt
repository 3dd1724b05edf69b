# The renderer's tests: OSMesa off-screen everywhere, plus one GLFW window test that
# ctest runs under xvfb-run (a virtual X display).
add_executable(handar_render_tests
  camera_test.cc
  gltf_model_test.cc
  test_scenes.cc)
target_link_libraries(handar_render_tests PRIVATE handar_render GTest::gtest GTest::gtest_main)
target_compile_definitions(handar_render_tests PRIVATE
  HANDAR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data")
gtest_discover_tests(handar_render_tests DISCOVERY_TIMEOUT 60)
