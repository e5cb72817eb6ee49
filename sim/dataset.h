#pragma once
// Datasets of eye-view images with exact labels: a batch (sim/batch.h: parallel, resumable, sharded,
// hashed) whose trials also write every k-th eye frame (PNG, with its camera model and eye pose in the
// metadata), its depth and object-id AOVs (EXR) and its label (sim/frame_label.h). Then, over all
// finished trials:
//   DIR/labels.jsonl      one line per frame, paths relative to DIR
//   DIR/annotations.json  COCO (bbox of the visible ball, a "centre" keypoint), with --format coco
// Domain randomisation comes from the scene's vary.* ranges (throw, ball size and colour, light).

#include <functional>
#include <string>

#include "scenes/scene.h"
#include "sim/batch.h"

namespace eyecatch::sim {

struct DatasetOptions {
  BatchOptions batch;  // out_dir, trials, jobs, shard, progress, writer_queue
  int every = 1;       // keep every k-th frame
  bool coco = false;
  // The frames' PNG and EXR compression (both lossless): fast by default, since encoding is a large
  // share of a dataset frame's cost.
  render::Compression compression = render::Compression::kFast;
};

void RunDataset(const scenes::Scene& base, const DatasetOptions& options);

// Rebuilds DIR/labels.jsonl (and annotations.json with coco) from the finished trials.
void WriteDatasetIndex(const std::string& dir, bool coco);

}  // namespace eyecatch::sim
