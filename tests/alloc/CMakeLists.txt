# No per-frame allocation in the steady state of the vision path: the stages run with the
# C allocation functions replaced by counting ones (counting_allocator.cc, this executable
# only).
add_executable(handar_alloc_tests steady_state_alloc_test.cc counting_allocator.cc)
target_include_directories(handar_alloc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(handar_alloc_tests PRIVATE handar_app handar_vision handar_gesture
  handar_thermal handar_synth GTest::gtest GTest::gtest_main)
gtest_discover_tests(handar_alloc_tests DISCOVERY_TIMEOUT 60)
