#pragma once
// The files a trial writes into its directory (sim/trial_runner.h), so that a new trial in the same
// directory can first take away the previous one's: a second `catch --out DIR` with fewer frames, or
// none, must not leave the first run's frames next to its own timeline. Only these names are touched;
// a user's other files in DIR stay.

#include <span>
#include <string>
#include <string_view>

namespace eyecatch::sim {

// Removes DIR/<name> for each name, with the temporaries an interrupted atomic write leaves
// (".name.partial" of sim/atomic_file.h, ".stem.partial.ext" of the image and video writers).
// Throws InputError naming a file that exists and cannot be removed.
void RemoveOutputFiles(const std::string& dir, std::span<const std::string_view> names);

// Removes what RunTrial writes: trial.json, timeline.csv, scene.yaml, timing.json, labels.jsonl,
// view.mp4, motion.bvh, and in DIR/eye the frames NNNNNN.png with their NNNNNN_depth.exr and NNNNNN_ids.exr
// (and their temporaries), the same in DIR/eye_left and DIR/eye_right (two eyes: the other eye's frames);
// each of these directories when that leaves it empty. Nothing when DIR does not exist.
void RemoveTrialOutputs(const std::string& dir);

}  // namespace eyecatch::sim
