add_library(handar_bench_cases STATIC vision_bench.cc render_bench.cc sign_digits_eval.cc
  thermal_eval.cc thermal_bench.cc)
target_include_directories(handar_bench_cases PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(handar_bench_cases PUBLIC handar_vision handar_synth handar_render
  handar_thermal benchmark::benchmark)

add_executable(handar_bench main.cc)
target_link_libraries(handar_bench PRIVATE handar_bench_cases)

add_executable(eval_sign_digits eval_main.cc)
target_link_libraries(eval_sign_digits PRIVATE handar_app)

add_executable(eval_thermal thermal_eval_main.cc)
target_link_libraries(eval_thermal PRIVATE handar_bench_cases)
