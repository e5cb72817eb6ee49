#include "sim/dataset.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/camera_model.h"
#include "core/error.h"
#include "sim/atomic_file.h"

namespace eyecatch::sim {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

void RunDataset(const scenes::Scene& base, const DatasetOptions& o) {
  if (o.every < 1) throw InputError("argument --every", "", "must be at least 1");
  BatchOptions b = o.batch;
  b.dataset = true;
  b.dataset_every = o.every;
  b.compression = o.compression;
  const bool coco = o.coco;
  b.write_index = [coco](const std::string& dir) { WriteDatasetIndex(dir, coco); };
  RunBatch(base, b);
}

namespace {

// The dataset's trials (those finished, with labels), in order.
std::vector<std::string> LabelledTrials(const fs::path& dir) {
  std::vector<std::string> trials;
  for (const auto& e : fs::directory_iterator(dir / "trials")) {
    const std::string name = e.path().filename().string();
    if (name.find(".partial") == std::string::npos && fs::exists(e.path() / "labels.jsonl")) trials.push_back(name);
  }
  std::sort(trials.begin(), trials.end());
  return trials;
}

// Calls f(trial, label) for every label line of every trial, its paths made relative to the dataset.
template <typename F>
void ForEachLabel(const fs::path& dir, const std::vector<std::string>& trials, F f) {
  for (const auto& t : trials) {
    std::ifstream in(dir / "trials" / t / "labels.jsonl");
    const std::string prefix = "trials/" + t + "/";
    for (std::string line; std::getline(in, line);) {
      ordered_json j = ordered_json::parse(line);
      j["trial"] = std::stoi(t);
      for (const char* k : {"image", "depth", "ids"}) j[k] = prefix + j[k].get<std::string>();
      f(t, j);
    }
  }
}

// `text` (a value as dump(1) writes it) nested `depth` levels deep in a dump(1) of its container.
std::string Nested(const std::string& text, int depth) {
  const std::string pad(static_cast<std::size_t>(depth), ' ');
  std::string out = pad;
  for (const char c : text) {
    out += c;
    if (c == '\n') out += pad;
  }
  return out;
}

// A top-level array of annotations.json written element by element (as ordered_json::dump(1) would
// write the whole file: the same bytes, without holding every element).
class StreamedArray {
 public:
  StreamedArray(AtomicFileWriter* out, const char* key) : out_(out) { out_->Append(std::string(" \"") + key + "\": ["); }
  void Add(const ordered_json& element) {
    out_->Append((n_++ ? ",\n" : "\n") + Nested(element.dump(1), 2));
  }
  void Close() { out_->Append(n_ ? "\n ]" : "]"); }

 private:
  AtomicFileWriter* out_;
  int n_ = 0;
};

// The COCO annotation of a label with a visible ball (COCO pixel coordinates put the first pixel's
// corner at 0, ours its centre: shifted by half a pixel).
ordered_json Annotation(const ordered_json& j, int id, int image_id, const fs::path& labels) {
  const auto& ball = j["ball"];
  if (!ball.contains("mask_rle") || !ball.contains("centre_visibility")) {
    throw InputError(labels.string(), "ball.mask_rle",
                     "labels of an older eyecatch (no mask): make the dataset again into a new --out");
  }
  const auto& box = ball["bbox_visible"];
  const double x0 = box[0], y0 = box[1], w = box[2].get<double>() - x0, h = box[3].get<double>() - y0;
  const auto& c = ball["centre_px"];
  return {{"id", id},
          {"image_id", image_id},
          {"category_id", 1},
          {"bbox", {x0 + 0.5, y0 + 0.5, w, h}},
          {"segmentation", ball["mask_rle"]},
          {"area", ball["visible_px"]},
          {"iscrowd", 0},
          {"keypoints", {c[0].get<double>() + 0.5, c[1].get<double>() + 0.5, ball["centre_visibility"]}},
          {"num_keypoints", ball["centre_visibility"].get<int>() > 0 ? 1 : 0}};
}

// annotations.json, streamed: two passes over the labels (the images, then their annotations), so
// a dataset of any length is indexed in the memory of one label.
void WriteCoco(const fs::path& dir, const std::vector<std::string>& trials) {
  AtomicFileWriter out((dir / "annotations.json").string());
  const ordered_json info = {{"description", "eyecatch eye-view frames"}, {"version", "1"}};
  // The frames are made by this MIT-licensed program from its own scenes: one licence for all.
  const ordered_json licenses =
      ordered_json::array({{{"id", 1}, {"name", "MIT License"}, {"url", "https://opensource.org/license/mit"}}});
  out.Append("{\n \"info\": " + Nested(info.dump(1), 1).substr(1) + ",\n \"licenses\": " +
             Nested(licenses.dump(1), 1).substr(1) + ",\n");
  StreamedArray images(&out, "images");
  int image_id = 0;
  ForEachLabel(dir, trials, [&](const std::string&, const ordered_json& j) {
    const CameraDescription cam = CameraDescription::Parse(j["camera"].get<std::string>());
    images.Add({{"id", ++image_id},
                {"file_name", j["image"]},
                {"width", static_cast<int>(cam.Get("width"))},
                {"height", static_cast<int>(cam.Get("height"))},
                {"license", 1}});
  });
  images.Close();
  out.Append(",\n");
  StreamedArray annotations(&out, "annotations");
  int annotation_id = 0;
  image_id = 0;
  ForEachLabel(dir, trials, [&](const std::string& t, const ordered_json& j) {
    ++image_id;
    if (j["ball"]["visible_px"].get<int>() == 0) return;
    annotations.Add(Annotation(j, ++annotation_id, image_id, dir / "trials" / t / "labels.jsonl"));
  });
  annotations.Close();
  const ordered_json categories = ordered_json::array(
      {{{"id", 1}, {"name", "ball"}, {"supercategory", "object"}, {"keypoints", {"centre"}}, {"skeleton", ordered_json::array()}}});
  out.Append(",\n \"categories\": " + Nested(categories.dump(1), 1).substr(1) + "\n}\n");
  out.Commit();
}

}  // namespace

void WriteDatasetIndex(const std::string& dir_text, bool coco) {
  const fs::path dir(dir_text);
  const std::vector<std::string> trials = LabelledTrials(dir);
  AtomicFileWriter labels((dir / "labels.jsonl").string());
  ForEachLabel(dir, trials, [&](const std::string&, const ordered_json& j) { labels.Append(j.dump() + "\n"); });
  labels.Commit();
  if (coco) {
    WriteCoco(dir, trials);
  } else {
    fs::remove(dir / "annotations.json");  // a previous run's, with --format coco: no longer true
  }
}

}  // namespace eyecatch::sim
