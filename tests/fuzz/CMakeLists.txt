# Fuzz targets (tests/fuzz/fuzz_target.h): one source per parser of outside input, its
# corpus in tests/fuzz/<target>/. Add a target by appending it here with its libraries.
set(HANDAR_FUZZ_TARGETS
  gltf
  config
  template_index
  camera_yaml
  hand_model
  thermal_meta
  thermal_frame
  frame_convert
  widget_layout
  surface
  obj_mesh
  thermal_rig
  contact_camera)
# The replay executable links the whole application (config, surface and contact_camera
# parse in src/app/).
set(HANDAR_FUZZ_LIBS handar_app)
# The libraries of each libFuzzer executable: only what its parser needs, so `make fuzz`
# builds a target without the whole application.
set(HANDAR_FUZZ_LIBS_gltf handar_render)
set(HANDAR_FUZZ_LIBS_config handar_contacts handar_gesture handar_scenes handar_io)
set(HANDAR_FUZZ_LIBS_template_index handar_gesture)
set(HANDAR_FUZZ_LIBS_camera_yaml handar_vision)
set(HANDAR_FUZZ_LIBS_hand_model handar_vision)
set(HANDAR_FUZZ_LIBS_thermal_meta handar_thermal)
set(HANDAR_FUZZ_LIBS_thermal_frame handar_thermal)
set(HANDAR_FUZZ_LIBS_frame_convert handar_io)
set(HANDAR_FUZZ_LIBS_widget_layout handar_thermal)
set(HANDAR_FUZZ_LIBS_surface handar_contacts handar_render handar_thermal)
set(HANDAR_FUZZ_LIBS_obj_mesh handar_contacts handar_render)
set(HANDAR_FUZZ_LIBS_thermal_rig handar_thermal)
set(HANDAR_FUZZ_LIBS_contact_camera handar_contacts handar_render)
# Sources of src/app/ a libFuzzer executable compiles itself instead of linking handar_app
# (which would make it build every subcommand).
set(HANDAR_FUZZ_SOURCES_config ${PROJECT_SOURCE_DIR}/src/app/config.cc
  ${PROJECT_SOURCE_DIR}/src/app/command_mapper.cc)
set(HANDAR_FUZZ_SOURCES_surface ${PROJECT_SOURCE_DIR}/src/app/surface_file.cc)
set(HANDAR_FUZZ_SOURCES_contact_camera ${PROJECT_SOURCE_DIR}/src/app/contact_pipeline.cc)
set(HANDAR_FUZZ_MUTATIONS 3000 CACHE STRING "random mutations per fuzz target in ctest")

option(HANDAR_LIBFUZZER "build one libFuzzer executable per target (clang, make fuzz)" OFF)

add_library(handar_fuzz_support STATIC fuzz_support.cc)
target_link_libraries(handar_fuzz_support PUBLIC handar_core)

if(HANDAR_LIBFUZZER)
  foreach(target ${HANDAR_FUZZ_TARGETS})
    add_executable(fuzz_${target} ${target}_fuzz.cc libfuzzer_main.cc ${HANDAR_FUZZ_SOURCES_${target}})
    target_link_libraries(fuzz_${target} PRIVATE handar_fuzz_support ${HANDAR_FUZZ_LIBS_${target}})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
  add_custom_target(fuzz_targets)
  foreach(target ${HANDAR_FUZZ_TARGETS})
    add_dependencies(fuzz_targets fuzz_${target})
  endforeach()
else()
  # Every target in one executable driven by replay_main.cc: the corpus and seeded
  # mutations, one ctest entry per target.
  set(sources replay_main.cc)
  foreach(target ${HANDAR_FUZZ_TARGETS})
    list(APPEND sources ${target}_fuzz.cc)
  endforeach()
  add_executable(handar_fuzz_replay ${sources})
  target_link_libraries(handar_fuzz_replay PRIVATE handar_fuzz_support ${HANDAR_FUZZ_LIBS})
  foreach(target ${HANDAR_FUZZ_TARGETS})
    add_test(NAME fuzz_${target}
      COMMAND handar_fuzz_replay ${target} ${CMAKE_CURRENT_SOURCE_DIR}/${target}
              --mutations ${HANDAR_FUZZ_MUTATIONS} --seed 1)
    set_tests_properties(fuzz_${target} PROPERTIES TIMEOUT 300)
  endforeach()
endif()
