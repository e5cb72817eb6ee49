#include "tools/eyecatch/coco_results.h"

#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.h"

namespace eyecatch::tools {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

ordered_json CocoResults(const ordered_json& detections, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot read the COCO annotations");
  ordered_json coco;
  try {
    coco = ordered_json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("not JSON: ") + e.what());
  }
  if (!coco.is_object() || !coco.contains("images") || !coco["images"].is_array() || !coco.contains("categories") ||
      !coco["categories"].is_array()) {
    throw InputError(path, "images", "expected COCO annotations with \"images\" and \"categories\"");
  }
  std::map<std::string, long long> ids;
  for (const auto& image : coco["images"]) {
    if (!image.is_object() || !image.contains("file_name") || !image["file_name"].is_string() ||
        !image.contains("id") || !image["id"].is_number_integer()) {
      throw InputError(path, "images", "each image needs \"id\" (an integer) and \"file_name\"");
    }
    ids[fs::path(image["file_name"].get<std::string>()).lexically_normal().generic_string()] = image["id"].get<long long>();
  }
  long long category = -1;
  for (const auto& c : coco["categories"]) {
    if (c.is_object() && c.value("name", "") == "ball" && c.contains("id") && c["id"].is_number_integer()) category = c["id"];
  }
  if (category < 0) throw InputError(path, "categories", "no category named \"ball\"");

  const fs::path base = fs::absolute(fs::path(path)).parent_path();  // "annotations.json" alone: the working directory
  ordered_json results = ordered_json::array();
  for (const auto& d : detections) {
    const std::string image = d["image"].get<std::string>();
    const std::string relative = fs::absolute(image).lexically_normal().lexically_relative(base.lexically_normal()).generic_string();
    const auto it = ids.find(relative);
    if (it == ids.end()) throw InputError(path, "images", "no image with file_name \"" + relative + "\" (" + image + ")");
    if (!d["measured"].get<bool>()) continue;  // no ball found: nothing to score
    const auto& b = d["bbox"];
    const double x0 = b[0], y0 = b[1], x1 = b[2], y1 = b[3];
    results.push_back({{"image_id", it->second},
                       {"category_id", category},
                       {"bbox", {x0 + 0.5, y0 + 0.5, x1 - x0, y1 - y0}},
                       {"score", d["score"]}});
  }
  return results;
}

}  // namespace eyecatch::tools
