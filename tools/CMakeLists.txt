# Authoring tools: not part of the handar binary.
add_executable(handar_make_models make_models.cc)
target_link_libraries(handar_make_models PRIVATE handar_models)

# The bundled hand model from the synthetic generator's outstretched left hand.
add_executable(handar_make_hand_model make_hand_model.cc)
target_link_libraries(handar_make_hand_model PRIVATE handar_scenes handar_vision)
