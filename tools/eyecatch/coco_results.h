#pragma once
// `eyecatch detect --format coco`: the detections as COCO results ([{image_id, category_id, bbox,
// score}]) that COCO's evaluation scores against a dataset's annotations.json. Image ids come from
// that file (an image is matched by its path relative to it, as file_name holds); the category is its
// "ball". bbox is the fitted ball's pixel box (stored_frames.h) in COCO's pixel convention (the first
// pixel's corner at 0: ours + 0.5); score (0..1) is how much of the fitted ball was seen and how well
// it explains the pixels: inside_fraction (the cap's share in the image) x visible_fraction (the seen
// coverage over the cap's), the latter inverted above 1 (more seen than the cap holds: a streak, a
// poor fit). A whole, well-fitted ball scores about 1 and ranks above a cut, covered or smeared one.

#include <string>

#include <nlohmann/json.hpp>

namespace eyecatch::tools {

// `detections` is StoredFramesResult::doc["detections"]. Throws InputError naming the annotations file
// when it is not COCO, has no "ball" category, or lacks one of the detected images.
nlohmann::ordered_json CocoResults(const nlohmann::ordered_json& detections, const std::string& annotations_path);

}  // namespace eyecatch::tools
