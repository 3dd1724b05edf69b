add_library(handar_bench_cases STATIC
  vision_bench.cc
  render_bench.cc
  sign_digits_eval.cc
  gesture_eval.cc
  capture_bench.cc
  pose_bench.cc
  thermal_eval.cc
  thermal_bench.cc
  numpad_eval.cc)
target_include_directories(handar_bench_cases PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(handar_bench_cases PUBLIC
  handar_app
  handar_vision
  handar_gesture
  handar_synth
  handar_scenes
  handar_render
  handar_io
  handar_thermal
  benchmark::benchmark)

add_executable(handar_bench main.cc)
target_link_libraries(handar_bench PRIVATE handar_bench_cases)

# What `handar bench` runs: the cases with handar's options and its medians table. It lies
# beside the handar binary, where the subcommand looks for it (src/app/cmd_bench.cc).
add_executable(handar-bench bench_runner.cc)
target_link_libraries(handar-bench PRIVATE handar_bench_cases handar_app)
set_target_properties(handar-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS handar-bench RUNTIME DESTINATION bin)

add_executable(eval_sign_digits eval_main.cc)
target_link_libraries(eval_sign_digits PRIVATE handar_app handar_bench_cases)

add_executable(eval_gestures eval_gestures_main.cc)
target_link_libraries(eval_gestures PRIVATE handar_app handar_bench_cases)
# The foundation measured on synthetic scenes (make eval-synth).
add_executable(eval_synth eval_synth.cc)
target_link_libraries(eval_synth PRIVATE handar_scenes handar_vision)
# Thermal touch, Table 1 protocol (make eval-thermal).
add_executable(eval_thermal thermal_eval_main.cc)
target_link_libraries(eval_thermal PRIVATE handar_bench_cases)
# The numpad experiment of Kurz 5.2.2 in simulation (make eval-numpad).
add_executable(eval_numpad numpad_eval_main.cc)
target_link_libraries(eval_numpad PRIVATE handar_bench_cases)
# Contact maps on simulated captures (make eval-contacts).
add_executable(eval_contacts eval_contacts.cc)
target_link_libraries(eval_contacts PRIVATE handar_app handar_bench_cases)
# The live pipeline end to end with the off-screen render, and memory over a long run
# (make soak; a short run in ctest).
add_executable(live_soak live_soak.cc)
target_link_libraries(live_soak PRIVATE handar_app handar_bench_cases)
