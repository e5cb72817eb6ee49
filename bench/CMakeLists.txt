# Google Benchmark programs. Speed is measured here, never asserted by a timed test; figures are
# reported as ratios against a baseline measured in the same run (the machine is noisy).
function(eyecatch_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_DEPS} eyecatch::flags benchmark::benchmark benchmark::benchmark_main)
endfunction()

eyecatch_bench(trial_bench SOURCES trial_bench.cc DEPS eyecatch::sim TBB::tbb)
eyecatch_bench(batch_bench SOURCES batch_bench.cc DEPS eyecatch::sim)
eyecatch_bench(filter_bench SOURCES filter_bench.cc DEPS eyecatch::estimator)
eyecatch_bench(motor_bench SOURCES motor_bench.cc DEPS eyecatch::motor)
eyecatch_bench(perception_bench SOURCES perception_bench.cc DEPS eyecatch::perception eyecatch::render ${OpenCV_LIBS})
eyecatch_bench(render_bench SOURCES render_bench.cc DEPS eyecatch::render)
