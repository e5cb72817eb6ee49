#include "sim/dataset.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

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

void WriteDatasetIndex(const std::string& dir_text, bool coco) {
  const fs::path dir(dir_text);
  std::vector<std::string> trials;
  for (const auto& e : fs::directory_iterator(dir / "trials")) {
    const std::string name = e.path().filename().string();
    if (name.find(".partial") == std::string::npos && fs::exists(e.path() / "labels.jsonl")) trials.push_back(name);
  }
  std::sort(trials.begin(), trials.end());
  std::string all;
  ordered_json images = ordered_json::array(), annotations = ordered_json::array();
  int image_id = 0, annotation_id = 0;
  for (const auto& t : trials) {
    std::ifstream in(dir / "trials" / t / "labels.jsonl");
    std::string line;
    const std::string prefix = "trials/" + t + "/";
    while (std::getline(in, line)) {
      ordered_json j = ordered_json::parse(line);
      j["trial"] = std::stoi(t);
      for (const char* k : {"image", "depth", "ids"}) j[k] = prefix + j[k].get<std::string>();
      all += j.dump() + "\n";
      if (!coco) continue;
      const CameraDescription cam = CameraDescription::Parse(j["camera"].get<std::string>());
      images.push_back({{"id", ++image_id},
                        {"file_name", j["image"]},
                        {"width", static_cast<int>(cam.Get("width"))},
                        {"height", static_cast<int>(cam.Get("height"))},
                        {"license", 1}});
      const auto& ball = j["ball"];
      if (ball["visible_px"].get<int>() == 0) continue;
      if (!ball.contains("mask_rle") || !ball.contains("centre_visibility")) {
        throw InputError((dir / "trials" / t / "labels.jsonl").string(), "ball.mask_rle",
                         "labels of an older eyecatch (no mask): make the dataset again into a new --out");
      }
      const auto& box = ball["bbox_visible"];
      const double x0 = box[0], y0 = box[1], w = box[2].get<double>() - x0, h = box[3].get<double>() - y0;
      const auto& c = ball["centre_px"];
      // COCO pixel coordinates put the first pixel's corner at 0, ours its centre: shift by half a pixel.
      annotations.push_back({{"id", ++annotation_id},
                             {"image_id", image_id},
                             {"category_id", 1},
                             {"bbox", {x0 + 0.5, y0 + 0.5, w, h}},
                             {"segmentation", ball["mask_rle"]},
                             {"area", ball["visible_px"]},
                             {"iscrowd", 0},
                             {"keypoints", {c[0].get<double>() + 0.5, c[1].get<double>() + 0.5, ball["centre_visibility"]}},
                             {"num_keypoints", ball["centre_visibility"].get<int>() > 0 ? 1 : 0}});
    }
  }
  WriteFileAtomic((dir / "labels.jsonl").string(), all);
  if (coco) {
    ordered_json c;
    c["info"] = {{"description", "eyecatch eye-view frames"}, {"version", "1"}};
    // The frames are made by this MIT-licensed program from its own scenes: one licence for all.
    c["licenses"] = ordered_json::array(
        {{{"id", 1}, {"name", "MIT License"}, {"url", "https://opensource.org/license/mit"}}});
    c["images"] = images;
    c["annotations"] = annotations;
    c["categories"] = ordered_json::array({{{"id", 1}, {"name", "ball"}, {"supercategory", "object"},
                                            {"keypoints", {"centre"}}, {"skeleton", ordered_json::array()}}});
    WriteFileAtomic((dir / "annotations.json").string(), c.dump(1) + "\n");
  } else {
    fs::remove(dir / "annotations.json");  // a previous run's, with --format coco: no longer true
  }
}

}  // namespace eyecatch::sim
