#pragma once
// `eyecatch report DIR`: an HTML page for a trial directory (what `catch --out DIR` writes, or a batch's
// trials/NNNNNN) or a batch directory (what `batch --out DIR` writes). The page links the directory's
// own files by relative paths, so page and directory can be moved together and opened from disk.
//
// Trial page: outcome and times, decision against apex, the estimator's and observer's statistics
// (trial.json), the plots (trial.png, hand_decomposition.png, when present), the third-person video
// (view.mp4, when present) and a strip of at most `max_eye_frames` eye frames (every Nth of
// eye/NNNNNN.png, when present), each with the blob perception found in it ringed (timeline.csv's
// blob_u, blob_v, blob_area_px): green where the estimator used this frame's measurement when it
// arrived (the row whose meas_t_s is the frame's: meas), orange where not, grey where the timeline
// cannot say (two arrived in one tick, the row keeps the later); meas_reason in the caption.
// Batch page: the catch rate with its 95% Wilson interval, summary.csv as a table whose trial numbers
// link to the trials' pages, and report.md and report.png when present; every finished trial's page is
// written too, as trials/NNNNNN/report.html (no hash of the manifest covers either page).
//
// Opened with `?selftest` in a browser, a page checks itself and writes the result as JSON into
// <pre id="selftest">: {"images": [{"src", "naturalWidth"}...], "video": null | {"canPlayType" (for
// H.264 High), "videoWidth" once `loadeddata` fired, or "error" (the MediaError code)}}.

#include <string>

namespace eyecatch::sim {

struct ReportOptions {
  std::string out_file;     // the page; empty: DIR/report.html
  int max_eye_frames = 24;  // in the trial page's strip
};

struct ReportResult {
  std::string page;     // the page written
  bool batch = false;   // DIR was a batch directory
  int trial_pages = 0;  // trial pages written (1 for a trial directory)
};

// Every page is built before any is written, and each is written atomically (sim/atomic_file.h), so bad
// input writes nothing. Throws InputError naming DIR when it is missing or neither a trial directory
// (no trial.json) nor a batch directory (no summary.csv), and naming the file when a trial.json,
// timeline.csv or summary.csv cannot be read or lacks a column the page needs.
ReportResult WriteReport(const std::string& dir, const ReportOptions& options);

}  // namespace eyecatch::sim
