eyecatch_module(sim
  SOURCES atomic_file.cc closed_loop.cc detector_options.cc trial_runner.cc trial_writer.cc
  PUBLIC_DEPS eyecatch::core eyecatch::scenes eyecatch::render eyecatch::perception eyecatch::estimator
              eyecatch::motor
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
