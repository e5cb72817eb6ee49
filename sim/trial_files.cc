#include "sim/trial_files.h"

#include <array>
#include <filesystem>
#include <regex>
#include <system_error>
#include <vector>

#include "core/error.h"

namespace eyecatch::sim {

namespace fs = std::filesystem;

namespace {

void Remove(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
  if (ec) throw InputError(p.string(), "", "cannot remove the previous run's output: " + ec.message());
}

// The trial's files at the top of DIR, as sim/trial_runner.cc names them.
constexpr std::array<std::string_view, 7> kTrialFiles = {"trial.json",  "timeline.csv", "scene.yaml", "timing.json",
                                                        "labels.jsonl", "view.mp4",     "motion.bvh"};

// An eye frame or one of its AOVs, finished ("000012.png") or a temporary (".000012_ids.partial.exr").
bool IsEyeFrameFile(const std::string& name) {
  static const std::regex kFrame(R"(\.?[0-9]{6}(_depth|_ids)?(\.partial)?\.(png|exr))");
  return std::regex_match(name, kFrame);
}

}  // namespace

void RemoveOutputFiles(const std::string& dir, std::span<const std::string_view> names) {
  if (!fs::is_directory(dir)) return;
  for (const std::string_view name : names) {
    const fs::path p = fs::path(dir) / name;
    Remove(p);
    Remove(p.parent_path() / ("." + p.filename().string() + ".partial"));
    Remove(p.parent_path() / ("." + p.stem().string() + ".partial" + p.extension().string()));
  }
}

void RemoveTrialOutputs(const std::string& dir) {
  if (!fs::is_directory(dir)) return;
  RemoveOutputFiles(dir, kTrialFiles);
  for (const char* name : {"eye", "eye_left", "eye_right"}) {
    const fs::path eye = fs::path(dir) / name;
    if (!fs::is_directory(eye)) continue;
    std::vector<fs::path> frames;  // collected first: removing while iterating is unspecified
    for (const auto& e : fs::directory_iterator(eye)) {
      if (e.is_regular_file() && IsEyeFrameFile(e.path().filename().string())) frames.push_back(e.path());
    }
    for (const auto& f : frames) Remove(f);
    if (fs::is_empty(eye)) Remove(eye);
  }
}

}  // namespace eyecatch::sim
