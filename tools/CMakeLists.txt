add_executable(eyecatch
  eyecatch/main.cc eyecatch/cmd_catch.cc eyecatch/cmd_detect.cc eyecatch/stored_frames.cc eyecatch/cmd_keys.cc eyecatch/cmd_render.cc eyecatch/plots.cc
  eyecatch/progress.cc eyecatch/scene_args.cc eyecatch/cmd_batch.cc eyecatch/cmd_dataset.cc eyecatch/cmd_regress.cc
  eyecatch/cmd_sweep.cc eyecatch/cmd_decompose.cc eyecatch/cmd_perception_grid.cc eyecatch/cmd_compare_human.cc
  eyecatch/csv_table.cc eyecatch/decomposition_output.cc eyecatch/data_dir.cc eyecatch/cmd_report.cc eyecatch/streak_json.cc)
target_link_libraries(eyecatch PRIVATE eyecatch::sim eyecatch::flags CLI11::CLI11 TBB::tbb nlohmann_json::nlohmann_json)
target_compile_definitions(eyecatch PRIVATE EYECATCH_VERSION="${PROJECT_VERSION}")
target_sources(eyecatch PRIVATE eyecatch/coco_results.cc)  # detect --format coco
# Every command includes CLI11 (header-only in Debian's 2.1.2; most of each file's compile time goes to
# its inline functions): the commands compile as a few unity files, so each compiles them once.
eyecatch_fast_compile(eyecatch <CLI/CLI.hpp> <nlohmann/json.hpp>)
set_target_properties(eyecatch PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)

# Plot scripts live next to the program (build/<preset>/share/eyecatch), found from its own path, and so
# do regress's references: a link to the source tree's, so the build-tree program run anywhere checks
# (and --update writes) the references of its checkout, as an installed one reads its installed copy.
foreach(script plot_trial.py plot_batch.py plot_sweep.py plot_decomposition.py)
  configure_file(plots/${script} ${CMAKE_BINARY_DIR}/share/eyecatch/${script} COPYONLY)
endforeach()
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/tests/golden ${CMAKE_BINARY_DIR}/share/eyecatch/golden SYMBOLIC)
