# Authoring tools: not part of the handar binary.
add_executable(handar_make_models make_models.cc)
target_link_libraries(handar_make_models PRIVATE handar_models)

# The bundled hand model: the detector's tips on the synthetic outstretched left hand.
add_executable(handar_make_hand_model make_hand_model.cc)
target_link_libraries(handar_make_hand_model PRIVATE handar_hand_model_fit)

# The README's picture: frames of the demo video side by side (make demo-strip).
add_executable(handar_make_demo_strip make_demo_strip.cc)
target_link_libraries(handar_make_demo_strip PRIVATE ${OpenCV_LIBS} opencv_videoio)

# Real-hand composites for training the hand map (scripts/hand-net, make hand-map).
add_executable(handar_make_composites make_composites.cc)
target_link_libraries(handar_make_composites PRIVATE handar_app)
