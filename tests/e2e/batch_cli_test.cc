// Batches, sweeps and datasets through the command line: byte-identical outputs whatever the number of
// jobs, resumption after kill -9, sharding and merging, verification, paired sweeps, labels.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "render/image_io.h"
#include "tests/e2e/run_eyecatch.h"
#include "tests/sanitizer.h"

namespace {

namespace fs = std::filesystem;

const std::string kScene = std::string(EYECATCH_SOURCE_DIR) + "/tests/data/small_batch.yaml";

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs eyecatch; batch, sweep and dataset get --quiet (and --no-plots where it applies).
int Eyecatch(const std::string& args) {
  std::string flags;
  for (const char* cmd : {"batch ", "sweep ", "dataset "}) {
    if (args.rfind(cmd, 0) == 0) flags = std::string(" --quiet") + (args.rfind("dataset", 0) == 0 ? "" : " --no-plots");
  }
  const std::string cmd = std::string(EYECATCH_EXE) + " " + args + flags + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Every file under dir (relative path -> bytes), without timing.json (wall-clock seconds).
std::map<std::string, std::string> Tree(const fs::path& dir) {
  std::map<std::string, std::string> t;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename() != "timing.json") t[fs::relative(e.path(), dir).string()] = Slurp(e.path());
  }
  return t;
}

class BatchCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("eyecatch_batch_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    // The reference: 4 trials, 2 jobs, uninterrupted.
    ASSERT_EQ(Eyecatch("batch " + kScene + " --trials 4 --jobs 2 --out " + (root_ / "ref").string()), 0);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static fs::path root_;
};
fs::path BatchCli::root_;

TEST_F(BatchCli, WritesTrialsManifestSummaryAndReport) {
  const fs::path ref = root_ / "ref";
  for (int i = 0; i < 4; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d", i);
    for (const char* f : {"trial.json", "timeline.csv", "scene.yaml", "timing.json"}) {
      EXPECT_TRUE(fs::exists(ref / "trials" / name / f)) << name << "/" << f;
    }
  }
  const auto manifest = nlohmann::json::parse(Slurp(ref / "manifest.json"));
  EXPECT_EQ(manifest["trials"].size(), 4u);
  EXPECT_EQ(manifest["eyecatch"]["threads_per_trial"], 1);
  EXPECT_FALSE(manifest["eyecatch"]["embree_isa"].get<std::string>().empty());
  EXPECT_EQ(manifest["trials"][2]["files"]["trial.json"].get<std::string>().size(), 64u);
  const std::string summary = Slurp(ref / "summary.csv");
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 5);
  EXPECT_NE(Slurp(ref / "report.md").find("Wilson interval"), std::string::npos);
  // The throws differ from trial to trial.
  EXPECT_NE(Slurp(ref / "trials/000000/scene.yaml"), Slurp(ref / "trials/000001/scene.yaml"));
}

TEST_F(BatchCli, SameBytesWithOneOrTwoJobs) {
  EYECATCH_SKIP_UNDER_ASAN("four more trials; the bytes are the release suite's to compare");
  ASSERT_EQ(Eyecatch("batch " + kScene + " --trials 4 --jobs 1 --out " + (root_ / "one").string()), 0);
  EXPECT_EQ(Tree(root_ / "one"), Tree(root_ / "ref"));
}

TEST_F(BatchCli, RerunSkipsFinishedTrials) {
  const fs::path dir = root_ / "ref";
  const auto before = fs::last_write_time(dir / "trials/000001/trial.json");
  ASSERT_EQ(Eyecatch("batch " + kScene + " --trials 4 --jobs 2 --out " + dir.string()), 0);
  EXPECT_EQ(fs::last_write_time(dir / "trials/000001/trial.json"), before);
  // Another batch in the same directory is refused.
  EXPECT_EQ(Eyecatch("batch " + kScene + " --trials 5 --out " + dir.string()), 2);
}

TEST_F(BatchCli, KilledRunResumesToTheSameBytes) {
  const fs::path dir = root_ / "killed";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = dir.string();
    execl(EYECATCH_EXE, EYECATCH_EXE, "batch", kScene.c_str(), "--trials", "4", "--jobs", "2", "--quiet", "--no-plots",
          "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it mid-batch: once the first trial is in place, while others are being written.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(dir / "trials" / "000000" / "trial.json") && !fs::exists(dir / "trials" / "000001" / "trial.json") &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the batch finished before it could be killed";
  EXPECT_FALSE(fs::exists(dir / "manifest.json"));
  ASSERT_EQ(Eyecatch("batch " + kScene + " --trials 4 --jobs 2 --out " + dir.string()), 0);
  EXPECT_EQ(Tree(dir), Tree(root_ / "ref"));
}

TEST_F(BatchCli, ShardsMergeIntoTheUnshardedBatch) {
  EYECATCH_SKIP_UNDER_ASAN("six more trials; merging is file work the release suite checks");
  for (int s = 0; s < 3; ++s) {
    ASSERT_EQ(Eyecatch("batch " + kScene + " --trials 4 --jobs 1 --shard " + std::to_string(s) + "/3 --out " +
                  (root_ / ("shard" + std::to_string(s))).string()),
              0);
  }
  const std::string shards = (root_ / "shard0").string() + " " + (root_ / "shard1").string() + " " + (root_ / "shard2").string();
  ASSERT_EQ(Eyecatch("merge " + shards + " --out " + (root_ / "merged").string()), 0);
  EXPECT_EQ(Tree(root_ / "merged"), Tree(root_ / "ref"));
  // A gap (shard 1 missing) and an overlap (shard 0 twice) are refused.
  EXPECT_EQ(Eyecatch("merge " + (root_ / "shard0").string() + " " + (root_ / "shard2").string() + " --out " +
                (root_ / "gap").string()),
            2);
  EXPECT_EQ(Eyecatch("merge " + shards + " " + (root_ / "shard0").string() + " --out " + (root_ / "overlap").string()), 2);
  EXPECT_FALSE(fs::exists(root_ / "gap" / "manifest.json"));
  EXPECT_EQ(Eyecatch("batch " + kScene + " --trials 4 --shard 3/3 --out " + (root_ / "bad").string()), 2);
  // Never over another batch (here one of 2 trials), nor into a directory of other files.
  ASSERT_EQ(Eyecatch("batch " + kScene + " --trials 2 --out " + (root_ / "other").string()), 0);
  const auto before = Tree(root_ / "other");
  EXPECT_EQ(Eyecatch("merge " + shards + " --out " + (root_ / "other").string()), 2);
  EXPECT_EQ(Tree(root_ / "other"), before);
  EXPECT_EQ(Eyecatch("merge " + shards + " --out " + (root_ / "other" / "trials").string()), 2);
}

TEST_F(BatchCli, VerifyFindsAChangedFile) {
  const fs::path copy = root_ / "verify";
  fs::copy(root_ / "ref", copy, fs::copy_options::recursive);
  EXPECT_EQ(Eyecatch("verify " + copy.string()), 0);
  { std::ofstream(copy / "trials/000002/timeline.csv", std::ios::app) << "tampered\n"; }
  EXPECT_EQ(Eyecatch("verify " + copy.string()), 1);
  EXPECT_EQ(Eyecatch("verify " + (root_ / "nothing").string()), 2);
}

// `verify` on a copy of `src` changed by `tamper`: its exit code and what it printed.
eyecatch::testing::RunResult VerifyTampered(const fs::path& src, const fs::path& copy,
                                            const std::function<void(const fs::path&)>& tamper) {
  fs::remove_all(copy);
  fs::copy(src, copy, fs::copy_options::recursive);
  tamper(copy);
  return eyecatch::testing::RunEyecatch("verify " + copy.string());
}

void Append(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::app | std::ios::binary) << bytes; }

TEST_F(BatchCli, VerifyCoversTheBatchIdentityAndReportsUnlistedFiles) {
  const fs::path ref = root_ / "ref";
  const auto untouched = VerifyTampered(ref, root_ / "v_none", [](const fs::path&) {});
  EXPECT_EQ(untouched.code, 0) << untouched.out;
  EXPECT_NE(untouched.out.find("ok: "), std::string::npos) << untouched.out;

  const auto identity = VerifyTampered(ref, root_ / "v_identity", [](const fs::path& d) {
    std::string j = Slurp(d / "batch.json");
    j.replace(j.find("\"trials\": 4"), 11, "\"trials\": 5");
    std::ofstream(d / "batch.json", std::ios::binary) << j;
  });
  EXPECT_EQ(identity.code, 1);
  EXPECT_NE(identity.out.find("changed: batch.json\n"), std::string::npos) << identity.out;

  const auto extra = VerifyTampered(ref, root_ / "v_extra", [](const fs::path& d) { Append(d / "trials/000001/notes.txt", "x"); });
  EXPECT_EQ(extra.code, 1);
  EXPECT_NE(extra.out.find("not in the manifest: trials/000001/notes.txt\n"), std::string::npos) << extra.out;

  const auto nested = VerifyTampered(ref, root_ / "v_nested", [](const fs::path& d) {
    fs::create_directories(d / "trials/000003/eye");
    Append(d / "trials/000003/eye/000000.png", "x");
  });
  EXPECT_EQ(nested.code, 1);
  EXPECT_NE(nested.out.find("not in the manifest: trials/000003/eye/000000.png\n"), std::string::npos) << nested.out;

  const auto top = VerifyTampered(ref, root_ / "v_top", [](const fs::path& d) { Append(d / "extra.csv", "x"); });
  EXPECT_EQ(top.code, 1);
  EXPECT_NE(top.out.find("not in the manifest: extra.csv\n"), std::string::npos) << top.out;

  // The unhashed files may change: the wall-clock seconds and the report plot.
  const auto unhashed = VerifyTampered(ref, root_ / "v_unhashed", [](const fs::path& d) {
    Append(d / "trials/000000/timing.json", " ");
    Append(d / "report.png", "x");
  });
  EXPECT_EQ(unhashed.code, 0) << unhashed.out;
}

TEST_F(BatchCli, VerifyCoversADatasetsLabelsAnnotationsAndFrames) {
  const fs::path dir = root_ / "v_dataset";
  ASSERT_EQ(Eyecatch("dataset " + kScene + " --trials 1 --every 8 --format coco --out " + dir.string()), 0);
  const auto untouched = VerifyTampered(dir, root_ / "vd_none", [](const fs::path&) {});
  EXPECT_EQ(untouched.code, 0) << untouched.out;

  const auto coco = VerifyTampered(dir, root_ / "vd_coco", [](const fs::path& d) {
    std::ofstream(d / "annotations.json", std::ios::binary) << "{}";
  });
  EXPECT_EQ(coco.code, 1);
  EXPECT_NE(coco.out.find("changed: annotations.json\n"), std::string::npos) << coco.out;

  const auto labels = VerifyTampered(dir, root_ / "vd_labels", [](const fs::path& d) {
    std::string text = Slurp(d / "labels.jsonl");
    ASSERT_GE(std::count(text.begin(), text.end(), '\n'), 2);
    text.erase(text.rfind('\n', text.size() - 2) + 1);  // the last line
    std::ofstream(d / "labels.jsonl", std::ios::binary) << text;
  });
  EXPECT_EQ(labels.code, 1);
  EXPECT_NE(labels.out.find("changed: labels.jsonl\n"), std::string::npos) << labels.out;

  const auto frame = VerifyTampered(dir, root_ / "vd_frame", [](const fs::path& d) {
    ASSERT_TRUE(fs::exists(d / "trials/000000/eye/000000.png"));
    Append(d / "trials/000000/eye/000000.png", std::string(1, '\0'));
  });
  EXPECT_EQ(frame.code, 1);
  EXPECT_NE(frame.out.find("changed: trials/000000/eye/000000.png\n"), std::string::npos) << frame.out;

  const auto gone = VerifyTampered(dir, root_ / "vd_gone", [](const fs::path& d) { fs::remove(d / "annotations.json"); });
  EXPECT_EQ(gone.code, 1);
  EXPECT_NE(gone.out.find("missing: annotations.json\n"), std::string::npos) << gone.out;
}

TEST_F(BatchCli, SweepSettingsShareTheirThrows) {
  EYECATCH_SKIP_UNDER_ASAN("four more trials; the sweep's pairing is the release suite's to check");
  const fs::path dir = root_ / "sweep";
  ASSERT_EQ(Eyecatch("sweep " + kScene + " --set motor.saccades=true,false --set eye.samples_per_pixel=1 --trials 2 --jobs 2 --out " +
                dir.string()),
            0);
  const std::string csv = Slurp(dir / "sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  for (const char* t : {"000000", "000001"}) {
    const auto a = nlohmann::json::parse(Slurp(dir / "settings/000" / "trials" / t / "trial.json"));
    const auto b = nlohmann::json::parse(Slurp(dir / "settings/001" / "trials" / t / "trial.json"));
    EXPECT_EQ(a["throw"], b["throw"]) << t;  // paired
    EXPECT_EQ(b["saccades"].size(), 0u);
  }
  // Setting 0 of the sweep is the same batch as the reference: same bytes for the same trials.
  EXPECT_EQ(Slurp(dir / "settings/000/trials/000001/timeline.csv"), Slurp(root_ / "ref/trials/000001/timeline.csv"));
}

TEST_F(BatchCli, DatasetLabelsAgreeWithTheImagesAndLoadAsCoco) {
  const fs::path dir = root_ / "dataset";
  ASSERT_EQ(Eyecatch("dataset " + kScene + " --trials 1 --every 4 --format coco --out " + dir.string()), 0);
  std::ifstream in(dir / "labels.jsonl");
  std::string line;
  int frames = 0, visible = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    ++frames;
    EXPECT_TRUE(fs::exists(dir / j["image"].get<std::string>()));
    EXPECT_TRUE(fs::exists(dir / j["depth"].get<std::string>()));
    EXPECT_TRUE(fs::exists(dir / j["ids"].get<std::string>()));
    const auto& b = j["ball"];
    if (b["visible_fraction"].get<double>() > 0.99 && b["radius_px"].get<double>() > 3) {
      // A fully visible ball: its visible box (rendered pixels) holds the projected centre and matches
      // the amodal box (the limb projected through the camera model) to a pixel on every side; a pixel
      // whose centre grazes the limb may go either way under the renderer's float rays, hence the slack.
      ++visible;
      const auto& box = b["bbox_visible"];
      const auto& amodal = b["bbox_amodal"];
      const double u = b["centre_px"][0], v = b["centre_px"][1];
      EXPECT_GT(u, box[0].get<double>());
      EXPECT_LT(u, box[2].get<double>());
      EXPECT_GT(v, box[1].get<double>());
      EXPECT_LT(v, box[3].get<double>());
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(box[k].get<double>(), amodal[k].get<double>(), 1.05) << k;
    }
  }
  EXPECT_GT(frames, 5);
  EXPECT_GT(visible, 3);
  // A dataset is a batch: its report too.
  const std::string report = Slurp(dir / "report.md");
  EXPECT_NE(report.find("1 of 1 trials finished"), std::string::npos) << report.substr(0, 300);
  EXPECT_NE(report.find("**Catch rate: "), std::string::npos) << report.substr(0, 300);
  const std::string coco_text = Slurp(dir / "annotations.json");
  const auto coco = nlohmann::json::parse(coco_text);
  // Streamed element by element (sim/dataset.cc), it is the very text of the whole object's dump.
  EXPECT_EQ(nlohmann::ordered_json::parse(coco_text).dump(1) + "\n", coco_text);
  EXPECT_EQ(coco["images"].size(), static_cast<std::size_t>(frames));
  EXPECT_GT(coco["annotations"].size(), 0u);
  EXPECT_EQ(coco["categories"][0]["name"], "ball");
  EXPECT_EQ(coco["annotations"][0]["bbox"].size(), 4u);
  // One licence, on every image.
  ASSERT_EQ(coco["licenses"].size(), 1u);
  for (const auto& image : coco["images"]) EXPECT_EQ(image["license"], coco["licenses"][0]["id"]);
  // Each mask (COCO's uncompressed RLE, column-major) is the id AOV's ball pixels, exactly.
  std::map<long, std::string> file_of;
  for (const auto& image : coco["images"]) file_of[image["id"].get<long>()] = image["file_name"].get<std::string>();
  for (const auto& a : coco["annotations"]) {
    std::string ids_path = file_of.at(a["image_id"].get<long>());
    ids_path.replace(ids_path.size() - 4, 4, "_ids.exr");
    const auto ids = eyecatch::render::ReadIdExr((dir / ids_path).string(), nullptr);
    const auto& seg = a["segmentation"];
    ASSERT_EQ(seg["size"], nlohmann::json::array({ids.height(), ids.width()}));
    std::size_t i = 0, ones = 0;
    bool inside = false;
    for (const auto& run : seg["counts"]) {
      for (std::size_t n = 0; n < run.get<std::size_t>(); ++n, ++i) {
        const int x = static_cast<int>(i / ids.height()), y = static_cast<int>(i % ids.height());
        ASSERT_LT(x, ids.width());
        ASSERT_EQ(ids.at(x, y) == 1, inside) << ids_path << " at " << x << "," << y;
        ones += inside;
      }
      inside = !inside;
    }
    EXPECT_EQ(i, ids.size()) << ids_path;
    EXPECT_EQ(ones, a["area"].get<std::size_t>()) << ids_path;
    EXPECT_GE(a["keypoints"][2].get<int>(), 0);
    EXPECT_LE(a["keypoints"][2].get<int>(), 2);
  }
  // detect --format coco: COCO results on the dataset's image ids, whose boxes overlap the annotated ones.
  std::string images;
  for (const auto& image : coco["images"]) images += " " + (dir / image["file_name"].get<std::string>()).string();
  ASSERT_EQ(Eyecatch("detect" + images + " --scene " + kScene + " --format coco --annotations " +
                     (dir / "annotations.json").string() + " --quiet --out " + (root_ / "results.json").string()),
            0);
  const auto results = nlohmann::json::parse(Slurp(root_ / "results.json"));
  ASSERT_TRUE(results.is_array());
  std::map<long, nlohmann::json> truth;
  for (const auto& a : coco["annotations"]) truth[a["image_id"].get<long>()] = a["bbox"];
  int matched = 0, considered = 0;
  for (const auto& r : results) {
    EXPECT_EQ(r["category_id"], coco["categories"][0]["id"]);
    EXPECT_GE(r["score"].get<double>(), 0.0);
    EXPECT_LE(r["score"].get<double>(), 1.0);
    ASSERT_TRUE(file_of.count(r["image_id"].get<long>()));
    const auto t = truth.find(r["image_id"].get<long>());
    if (t == truth.end()) continue;
    const auto &b = r["bbox"], &g = t->second;
    if (g[2].get<double>() < 6 || g[3].get<double>() < 6) continue;  // a pixel's shift halves a tiny box's IoU
    ++considered;
    const double ix = std::max(0.0, std::min(b[0].get<double>() + b[2].get<double>(), g[0].get<double>() + g[2].get<double>()) -
                                        std::max(b[0].get<double>(), g[0].get<double>()));
    const double iy = std::max(0.0, std::min(b[1].get<double>() + b[3].get<double>(), g[1].get<double>() + g[3].get<double>()) -
                                        std::max(b[1].get<double>(), g[1].get<double>()));
    const double inter = ix * iy, uni = b[2].get<double>() * b[3].get<double>() + g[2].get<double>() * g[3].get<double>() - inter;
    matched += inter / uni > 0.5;
  }
  EXPECT_GT(considered, 3);
  EXPECT_GE(matched, considered * 3 / 4) << results.dump();
  // A dataset is another batch than the plain one, and frames every 4 ticks another than every 8:
  // neither resumes into the other's directory.
  EXPECT_EQ(Eyecatch("dataset " + kScene + " --trials 1 --every 8 --out " + dir.string()), 2);
  EXPECT_EQ(Eyecatch("dataset " + kScene + " --trials 4 --out " + (root_ / "ref").string()), 2);
}

}  // namespace
