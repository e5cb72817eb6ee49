# libFuzzer harnesses (the `fuzz` preset: clang, ASan + UBSan). See README.md here.
add_executable(scene_loader_fuzz scene_loader_fuzz.cc)
target_link_libraries(scene_loader_fuzz PRIVATE eyecatch::scenes eyecatch::flags)
target_link_options(scene_loader_fuzz PRIVATE -fsanitize=fuzzer)
