# The built-in default scene is scenes/default.yaml, compiled in so `eyecatch catch` needs no file.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/default.yaml EYECATCH_DEFAULT_SCENE)
configure_file(default_scene.cc.in ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS default.yaml)

eyecatch_module(scenes
  SOURCES ball_flight.cc humanoid.cc key_kinds.cc scene_loader.cc scene_keys.cc scene_schema.cc trial_variation.cc ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cc
  PUBLIC_DEPS eyecatch::core
  PRIVATE_DEPS yaml-cpp)
