# Authoring tools: not part of the handar binary.
add_executable(handar_make_models make_models.cc)
target_link_libraries(handar_make_models PRIVATE handar_models)
