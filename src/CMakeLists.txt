# Each library compiles as unity sources of up to 8 files (CMake's UNITY_BUILD), so the
# heavy headers (OpenCV, Eigen, nlohmann-json, CLI11) are parsed and instantiated once per
# batch instead of once per file: about half the compile time of a cold build of handar.
# A file's helpers in its anonymous namespace must therefore not clash with another
# file's of the same library. HANDAR_UNITY_BUILD=OFF compiles file by file (make tidy).
option(HANDAR_UNITY_BUILD "compile each library of src/ as unity batches" ON)
set(CMAKE_UNITY_BUILD ${HANDAR_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
# Compiled on their own: helpers that share a name with another file's of their library.
set_source_files_properties(vision/fingertips.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

configure_file(core/version.h.in ${CMAKE_BINARY_DIR}/generated/core/version.h @ONLY)

add_library(handar_core STATIC
  core/atomic_file.cc
  core/json_params.cc
  core/paths.cc
  core/types.cc
  io/image_io.cc
  io/thermal_sequence.cc)
target_include_directories(handar_core PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(handar_core PRIVATE HANDAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(handar_core PUBLIC nlohmann_json::nlohmann_json ${OpenCV_LIBS})

# Frame sources (src/io/): V4L2 capture against the kernel API, frame converters, video
# files and image folders through OpenCV.
find_package(Threads REQUIRED)
add_library(handar_io STATIC
  io/camera_source.cc
  io/frame_convert.cc
  io/image_folder_source.cc
  io/latest_frame_source.cc
  io/open_frame_source.cc
  io/v4l2_device.cc
  io/v4l2_query.cc
  io/v4l2_stream.cc
  io/video_capture_source.cc)
# videoio: VideoCapture for files and the camera fallback (imported by OpenCV's config).
target_link_libraries(handar_io PUBLIC handar_core ${OpenCV_LIBS} opencv_videoio Threads::Threads)

add_library(handar_vision STATIC
  vision/skin_segmenter.cc
  vision/still_background.cc
  vision/capsule.cc
  vision/hand_colour.cc
  vision/faces.cc
  vision/hand_map.cc
  vision/hand_extractor.cc
  vision/fingertips.cc
  vision/finger_identity.cc
  vision/fingertip_tracker.cc
  vision/hand_features.cc
  vision/camera_model.cc
  vision/file_storage.cc
  vision/file_storage_yaml.cc
  vision/camera_calibration.cc
  vision/hand_model.cc
  vision/hand_pose.cc
  vision/planar_pose.cc
  vision/pose_filter.cc
  vision/hand_calibration.cc
  vision/square_morphology.cc
  vision/outer_contours.cc
  vision/chamfer_distance.cc
  vision/upsample.cc)
target_link_libraries(handar_vision PUBLIC handar_core Eigen3::Eigen ${OpenCV_LIBS} opencv_calib3d
  opencv_objdetect opencv_dnn)

add_library(handar_gesture STATIC
  gesture/hand_template.cc
  gesture/template_store.cc
  gesture/gesture_classifier.cc
  gesture/gesture_hand.cc)
target_link_libraries(handar_gesture PUBLIC handar_core Eigen3::Eigen ${OpenCV_LIBS})

add_library(handar_synth STATIC
  synth/silhouette.cc
  synth/thermal_material.cc
  synth/thermal_protocol.cc
  synth/thermal_scene.cc
  synth/thermal_surface.cc
  synth/thermal_rig.cc)
target_link_libraries(handar_synth PUBLIC handar_core ${OpenCV_LIBS})
# The simulated visible/thermal rig renders through the calibrated camera models.
target_link_libraries(handar_synth PUBLIC handar_thermal)

# Thermal touch (src/thermal/): the Kurz 4.2 baseline (OpenCV's SimpleBlobDetector) and
# the touch detector with its residual-heat memory (features2d imported like calib3d below).
add_library(handar_thermal STATIC
  thermal/contrast_components.cc
  thermal/kurz_detector.cc
  thermal/touch_detector.cc
  thermal/box_blur.cc
  thermal/widget_layout.cc
  thermal/surface_mapper.cc
  thermal/surface_target.cc
  thermal/thermal_calibration.cc)
target_link_libraries(handar_thermal PUBLIC handar_core ${OpenCV_LIBS} opencv_features2d)
# Surface mapping: camera models and chessboard calibration (vision), ArUco surface targets.
target_link_libraries(handar_thermal PUBLIC handar_vision opencv_aruco)

# The renderer (src/render/): GL entry points are loaded at run time (render/gl_api.h),
# so neither libGL nor libOSMesa's gl* symbols are linked; only OSMesa's context
# functions and GLFW.
find_package(glfw3 3.3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
add_library(handar_render STATIC
  render/camera.cc
  render/contact_shadow.cc
  render/gl_api.cc
  render/gl_mesh.cc
  render/gl_texture.cc
  render/glfw_context.cc
  render/gltf_accessor.cc
  render/gltf_mesh.cc
  render/gltf_model.cc
  render/gltf_writer.cc
  render/gpu_model.cc
  render/model_pose.cc
  render/obj_model.cc
  render/object_views.cc
  render/osmesa_context.cc
  render/overlay.cc
  render/render_context.cc
  render/renderer.cc
  render/scene_description.cc
  render/snapshots.cc
  render/shader_program.cc)
# calib3d: Rodrigues and projectPoints (imported by OpenCV's config with every module).
target_link_libraries(handar_render PUBLIC handar_core ${OpenCV_LIBS} opencv_calib3d
  PRIVATE glfw TinyGLTF::TinyGLTF ${OSMESA_LIBRARY})

# Generated models (teapot, material panels) for assets/models and the tests.
add_library(handar_models STATIC
  synth/teapot.cc
  synth/test_models.cc)
target_link_libraries(handar_models PUBLIC handar_render)

# Synthetic scenes with ground truth: posed, rendered hands (src/synth/scene_generator.h);
# aruco for the marker card.
add_library(handar_scenes STATIC
  synth/background_pool.cc
  synth/hand_composite.cc
  synth/hand_pose.cc
  synth/palm_relief.cc
  synth/scene_generator.cc
  synth/scene_models.cc
  synth/scene_truth.cc
  synth/detection_score.cc)
target_link_libraries(handar_scenes PUBLIC handar_render ${OpenCV_LIBS} opencv_aruco)
# The bundled hand model fitted to the detector's tips on rendered scenes.
add_library(handar_hand_model_fit STATIC synth/hand_model_fit.cc)
target_link_libraries(handar_hand_model_fit PUBLIC handar_scenes handar_vision)

# Contact maps (src/contacts/): warm regions per view, ray casts into the mesh, fusion
# over the cameras (paper 002); the simulated capture beside them.
add_library(handar_contacts STATIC
  contacts/contact_mapper.cc
  contacts/triangle_mesh.cc
  contacts/warm_regions.cc)
target_link_libraries(handar_contacts PUBLIC handar_render handar_thermal handar_vision
  Eigen3::Eigen ${OpenCV_LIBS} opencv_calib3d)
add_library(handar_contact_capture STATIC synth/contact_capture.cc)
target_link_libraries(handar_contact_capture PUBLIC handar_contacts handar_models handar_synth)

add_library(handar_app STATIC
  app/config.cc
  app/json_out.cc
  app/cli_common.cc
  app/cmd_detect.cc
  app/cmd_config.cc
  app/cmd_bench.cc
  app/cmd_gesture.cc
  app/cmd_render_snapshots.cc
  app/cmd_devices.cc
  app/cmd_synth.cc
  app/frame_inputs.cc
  app/pose_pipeline.cc
  app/cmd_pose.cc
  app/cmd_calibrate.cc
  app/cmd_replay.cc
  app/cmd_eval_occlusion.cc
  app/cmd_eval_pose.cc
  app/cmd_eval_gestures.cc
  app/cmd_eval_hands.cc
  app/pool_runs.cc
  app/eval_pose_pool.cc
  app/pose_tally.cc
  app/cmd_touch.cc
  app/cmd_synth_thermal.cc
  app/cmd_calibrate_thermal.cc
  app/cmd_locate_surface.cc
  app/cmd_record_templates.cc
  app/mask_preview.cc
  app/contact_pipeline.cc
  app/cmd_contacts.cc
  app/cmd_synth_contacts.cc
  app/command_mapper.cc
  app/ar_pipeline.cc
  app/ar_view.cc
  app/hand_occluder.cc
  app/events.cc
  app/ar_session.cc
  app/live_loop.cc
  app/live_recording.cc
  app/cmd_run.cc
  app/cmd_demo.cc
  app/surface_file.cc
  app/widget_view.cc)
target_link_libraries(handar_app PUBLIC
  handar_vision
  handar_gesture
  handar_render
  handar_scenes
  handar_synth
  handar_thermal
  handar_io
  handar_contact_capture
  CLI11::CLI11)
# Recordings in and MP4 out (frame_inputs, replay); the ArUco comparison of eval-pose.
target_link_libraries(handar_app PUBLIC opencv_videoio opencv_aruco)

add_executable(handar app/main.cc)
target_link_libraries(handar PRIVATE handar_app)
set_target_properties(handar PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS handar RUNTIME DESTINATION bin)
