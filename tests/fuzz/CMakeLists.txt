# libFuzzer harnesses, built in the sanitizer tree (the asan preset: clang, ASan + UBSan). See
# README.md here. libFuzzer steers by the coverage of the code under test: the loader's sources are
# instrumented for it, and nothing else (the instrumentation would slow the rest of the suite, which
# runs in the same tree).
set_property(SOURCE ${PROJECT_SOURCE_DIR}/scenes/scene_loader.cc ${PROJECT_SOURCE_DIR}/scenes/scene_schema.cc
  TARGET_DIRECTORY eyecatch_scenes APPEND PROPERTY COMPILE_OPTIONS -fsanitize=fuzzer-no-link)

add_executable(scene_loader_fuzz scene_loader_fuzz.cc)
target_link_libraries(scene_loader_fuzz PRIVATE eyecatch::scenes eyecatch::flags)
target_compile_options(scene_loader_fuzz PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(scene_loader_fuzz PRIVATE -fsanitize=fuzzer)
