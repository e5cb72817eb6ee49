// `eyecatch report` and motion.bvh as a user meets them: a short real catch and a two-trial batch, their
// pages opened in headless Chromium (every image decoded, the video playable), each detection marker
// checked against the timeline, and the BVH parsed and run through forward kinematics against the
// timeline's palm.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scenes/humanoid.h"
#include "tests/e2e/run_eyecatch.h"
#include "tests/sim/bvh_reader.h"

namespace {

namespace fs = std::filesystem;

using eyecatch::testing::RunEyecatch;
using eyecatch::testing::RunResult;
using eyecatch::testing::Slurp;

const std::string kScene = std::string(EYECATCH_SOURCE_DIR) + "/tests/data/small_batch.yaml";
// A small third-person view keeps the catch's video cheap.
const std::string kCheap = " --set 'third_person.image_size=[240,160]' --quiet";

// The rows of a CSV eyecatch wrote, by column name.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t Col(const std::string& name) const {
    for (std::size_t c = 0; c < header.size(); ++c) {
      if (header[c] == name) return c;
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double Num(std::size_t row, const std::string& name) const {
    const std::string& s = rows[row][Col(name)];
    return s.empty() ? NAN : std::stod(s);
  }
};

Table ReadCsv(const fs::path& p) {
  Table t;
  std::istringstream in(Slurp(p));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    (t.header.empty() ? t.header : t.rows.emplace_back()) = cells;
  }
  return t;
}

std::optional<std::string> FindChromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"}) {
    if (fs::exists(p)) return std::string(p);
  }
  return std::nullopt;
}

// The page opened with ?selftest in headless Chromium: the JSON its script wrote into <pre id="selftest">.
nlohmann::json SelfTest(const std::string& chromium, const fs::path& page, const fs::path& profile) {
  const RunResult r = eyecatch::testing::RunCommand(
      chromium + " --headless=new --no-sandbox --disable-gpu --disable-dev-shm-usage --no-first-run --no-default-browser-check --user-data-dir=" +
      profile.string() + " --virtual-time-budget=5000 --dump-dom 'file://" + page.string() + "?selftest'");
  EXPECT_EQ(r.code, 0) << r.err;
  std::smatch m;
  if (!std::regex_search(r.out, m, std::regex("<pre id=\"selftest\">([^<]*)</pre>"))) {
    ADD_FAILURE() << "no self-test result in the page's DOM:\n" << r.out.substr(r.out.size() > 2000 ? r.out.size() - 2000 : 0);
    return nlohmann::json::object();
  }
  std::string text = m[1];
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{{"&quot;", "\""}, {"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
    for (std::size_t at; (at = text.find(from)) != std::string::npos;) text.replace(at, from.size(), to);
  }
  return nlohmann::json::parse(text);
}

std::string PercentDecoded(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// Every src and href of the page: relative, and naming a file that exists beside the page.
std::vector<std::string> CheckLinks(const fs::path& page) {
  const std::string html = Slurp(page);
  std::vector<std::string> links;
  const std::regex link("(?:src|href)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator(); ++it) {
    const std::string href = (*it)[1];
    links.push_back(href);
    EXPECT_TRUE(href.find(':') == std::string::npos && href.front() != '/') << "not relative: " << href;
    EXPECT_TRUE(fs::exists(page.parent_path() / PercentDecoded(href))) << page << " links " << href;
  }
  return links;
}

class Report : public ::testing::Test {
 protected:
  // A HEAVY test (not built under the sanitizers: the pages are strings, and the BVH writer has its
  // own sanitizer tests, MotionBvh).
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("eyecatch_report_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    RunResult r = RunEyecatch("catch " + kScene + kCheap + " --out " + (root_ / "trial").string());
    ASSERT_EQ(r.code, 0) << r.err;
    r = RunEyecatch("batch " + kScene + " --trials 2 --jobs 2 --frames --no-plots --quiet --out " + (root_ / "batch").string());
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    if (!root_.empty()) fs::remove_all(root_);
  }
  static fs::path root_;
};
fs::path Report::root_;

TEST_F(Report, TrialPageShowsItsFilesAndTheDetectionsInChromium) {
  const fs::path trial = root_ / "trial", page = trial / "report.html";
  const RunResult r = RunEyecatch("report " + trial.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(page.string()), std::string::npos) << r.out;
  const std::string html = Slurp(page);
  const auto trial_json = nlohmann::json::parse(Slurp(trial / "trial.json"));
  EXPECT_NE(html.find("<td>" + trial_json["outcome"].get<std::string>() + "</td>"), std::string::npos);
  for (const char* part : {"<video controls", "src=\"view.mp4\"", "src=\"trial.png\"", "position_rmse_m", "nees_mean",
                           "visual_delay_s", "decision - apex", "href=\"motion.bvh\""}) {
    EXPECT_NE(html.find(part), std::string::npos) << part;
  }
  CheckLinks(page);

  // A ring where the frame's row has its blob; green where the frame's own measurement was used, i.e. the
  // row that delivered it (meas_t_s after the previous frame, by this one) has meas 1; grey where a
  // later frame's measurement arrived in the same tick and took the record.
  const Table timeline = ReadCsv(trial / "timeline.csv");
  auto expected_class = [&](std::size_t i) -> std::string {
    const double after = i > 0 ? timeline.Num(i - 1, "t_s") : -1.0, by = timeline.Num(i, "t_s") + 1e-7;
    bool later = false;
    for (std::size_t j = i; j < timeline.rows.size(); ++j) {
      const double m = timeline.Num(j, "meas_t_s");
      if (m > after + 1e-7 && m <= by) return timeline.rows[j][timeline.Col("meas")] == "1" ? "used" : "unused";
      later = later || m > by;
    }
    return timeline.rows[i][timeline.Col("meas_reason")] == "latency" && later ? "unknown" : "unused";
  };
  const std::regex figure(
      "alt=\"eye frame ([0-9]+)\"><svg[^>]*>(<circle class=\"(used|unused|unknown)\" cx=\"([-0-9.]+)\" cy=\"([-0-9.]+)\")?");
  int figures = 0, rings = 0, used = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), figure); it != std::sregex_iterator(); ++it, ++figures) {
    const auto& m = *it;
    const std::size_t row = std::stoul(m[1]);
    ASSERT_LT(row, timeline.rows.size());
    const double u = timeline.Num(row, "blob_u"), v = timeline.Num(row, "blob_v");
    EXPECT_EQ(m[2].matched, std::isfinite(u)) << "frame " << row;
    if (!m[2].matched) continue;
    ++rings;
    EXPECT_NEAR(std::stod(m[4]), u + 0.5, 0.006) << "frame " << row;
    EXPECT_NEAR(std::stod(m[5]), v + 0.5, 0.006) << "frame " << row;
    EXPECT_EQ(m[3], expected_class(row)) << "frame " << row;
    used += m[3] == "used";
  }
  EXPECT_GE(figures, 12);
  EXPECT_LE(figures, 24);
  EXPECT_GT(used, 0);
  EXPECT_LT(used, rings);  // the small eye misses some: both kinds were checked

  const std::optional<std::string> chromium = FindChromium();
  if (!chromium) GTEST_SKIP() << "chromium is not installed (tools/debian-packages.txt lists it): the page was not opened";
  const nlohmann::json st = SelfTest(*chromium, page, root_ / "chromium-trial");
  ASSERT_TRUE(st.contains("images")) << st.dump();
  const std::size_t plots = fs::exists(trial / "trial.png") + fs::exists(trial / "hand_decomposition.png");
  EXPECT_EQ(st["images"].size(), static_cast<std::size_t>(figures) + plots);  // the strip and the plots
  for (const auto& img : st["images"]) EXPECT_GT(img["naturalWidth"].get<int>(), 0) << img.dump();
  ASSERT_TRUE(st["video"].is_object()) << st.dump();
  EXPECT_NE(st["video"]["canPlayType"].get<std::string>(), "") << st.dump();
  EXPECT_FALSE(st["video"].contains("error")) << st.dump();
  EXPECT_EQ(st["video"].value("videoWidth", 0), 240) << st.dump();
}

TEST_F(Report, BatchPageLinksEveryTrialPageAndTheBatchStillVerifies) {
  const fs::path batch = root_ / "batch", page = root_ / "pages" / "batch page.html";
  const RunResult r = RunEyecatch("report " + batch.string() + " --out '" + page.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 trial pages"), std::string::npos) << r.out;
  const std::string html = Slurp(page);
  const Table summary = ReadCsv(batch / "summary.csv");
  int caught = 0;
  for (std::size_t i = 0; i < summary.rows.size(); ++i) caught += summary.rows[i][summary.Col("caught")] == "1";
  EXPECT_NE(html.find("Catch rate: " + std::to_string(caught) + " of 2 trials"), std::string::npos);
  const std::vector<std::string> links = CheckLinks(page);
  for (const char* trial : {"000000", "000001"}) {
    const std::string href = std::string("../batch/trials/") + trial + "/report.html";
    EXPECT_NE(std::find(links.begin(), links.end(), href), links.end()) << href;
    const std::vector<std::string> back = CheckLinks(batch / "trials" / trial / "report.html");
    EXPECT_NE(std::find(back.begin(), back.end(), "../../../pages/batch%20page.html"), back.end());
  }
  EXPECT_TRUE(fs::exists(batch / "report.png") == (html.find("report.png") != std::string::npos));
  // The pages are not results: verify still finds every file as the manifest has it.
  const RunResult v = RunEyecatch("verify " + batch.string());
  EXPECT_EQ(v.code, 0) << v.out;

  const std::optional<std::string> chromium = FindChromium();
  if (!chromium) GTEST_SKIP() << "chromium is not installed (tools/debian-packages.txt lists it): the page was not opened";
  const nlohmann::json st = SelfTest(*chromium, batch / "trials" / "000001" / "report.html", root_ / "chromium-batch");
  ASSERT_TRUE(st.contains("images")) << st.dump();
  EXPECT_GE(st["images"].size(), 12u);  // the eye strip (--frames); batch trials have no plots or video
  for (const auto& img : st["images"]) EXPECT_GT(img["naturalWidth"].get<int>(), 0) << img.dump();
  EXPECT_TRUE(st["video"].is_null());
}

TEST_F(Report, BadInputExitsWithTwoAndWritesNothing) {
  RunResult r = RunEyecatch("report " + (root_ / "nowhere").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find((root_ / "nowhere").string() + ": no such directory"), std::string::npos) << r.err;

  const fs::path other = root_ / "not_a_trial";
  fs::create_directories(other);
  std::ofstream(other / "notes.txt") << "mine";
  r = RunEyecatch("report " + other.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("neither a trial directory"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(other / "report.html"));

  const fs::path broken = root_ / "broken_trial";
  fs::create_directories(broken);
  std::ofstream(broken / "trial.json") << "{\"outcome\": ";
  r = RunEyecatch("report " + broken.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find((broken / "trial.json").string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(broken / "report.html"));

  // A batch whose summary has a bad row: no page at all, not even the trials' that came before it.
  const fs::path copy = root_ / "broken_batch";
  fs::copy(root_ / "batch", copy, fs::copy_options::recursive);
  for (const char* t : {"000000", "000001"}) fs::remove(copy / "trials" / t / "report.html");
  fs::remove(copy / "report.html");
  std::ofstream(copy / "summary.csv", std::ios::app) << "2,3,caught\n";
  r = RunEyecatch("report " + copy.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find((copy / "summary.csv").string() + ":4"), std::string::npos) << r.err;
  for (const char* t : {"000000", "000001"}) EXPECT_FALSE(fs::exists(copy / "trials" / t / "report.html")) << t;
  EXPECT_FALSE(fs::exists(copy / "report.html"));
}

// ---- motion.bvh ----

using eyecatch::testing::Bvh;
using eyecatch::testing::EndSites;
using eyecatch::testing::ParseBvh;

TEST_F(Report, MotionBvhIsTheHumanoidAndReproducesThePalm) {
  const fs::path trial = root_ / "trial";
  const Bvh bvh = ParseBvh(Slurp(trial / "motion.bvh"));
  ASSERT_EQ(bvh.joints.size(), static_cast<std::size_t>(eyecatch::scenes::kNumLinks));
  for (int l = 0; l < eyecatch::scenes::kNumLinks; ++l) {
    const auto link = static_cast<eyecatch::scenes::Link>(l);
    EXPECT_EQ(bvh.joints[l].name, eyecatch::scenes::LinkName(link));
    const int parent = l == 0 ? -1 : eyecatch::scenes::ParentLink(link);
    EXPECT_EQ(bvh.joints[l].parent, parent) << bvh.joints[l].name;
    const std::vector<std::string> rotations = {"Zrotation", "Xrotation", "Yrotation"};
    std::vector<std::string> want = rotations;
    if (l == 0) want.insert(want.begin(), {"Xposition", "Yposition", "Zposition"});
    EXPECT_EQ(bvh.joints[l].channels, want) << bvh.joints[l].name;
  }
  EXPECT_NEAR(bvh.joints[eyecatch::scenes::kRForearm].offset.norm(), 30.0, 1e-3);  // the upper arm, in cm

  const Table timeline = ReadCsv(trial / "timeline.csv");
  const double last_t = timeline.Num(timeline.rows.size() - 1, "t_s");
  EXPECT_NEAR(bvh.frame_time, 0.01, 1e-9);
  EXPECT_EQ(bvh.frames, std::lround(last_t / 0.01) + 1);
  ASSERT_EQ(bvh.motion.size(), static_cast<std::size_t>(bvh.frames));
  for (const auto& line : bvh.motion) ASSERT_EQ(line.size(), 6u + 3u * (eyecatch::scenes::kNumLinks - 1));

  // Every tick is a frame; the catching hand's End Site, back in world axes and metres, is its palm.
  const bool right = Slurp(trial / "scene.yaml").find("hand: left") == std::string::npos;
  const std::string hand = right ? "r_hand" : "l_hand";
  double worst = 0, travel = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < timeline.rows.size(); ++i) {
    const long k = std::lround(timeline.Num(i, "t_s") / 0.01);
    const Eigen::Vector3d p = EndSites(bvh, bvh.motion.at(k)).at(hand) / 100.0;  // BVH (X, Y, Z) = world (y, z, x)
    const Eigen::Vector3d palm_W(p.z(), p.x(), p.y());
    const Eigen::Vector3d want(timeline.Num(i, "hand_x"), timeline.Num(i, "hand_y"), timeline.Num(i, "hand_z"));
    if (i == 0) first = want;
    worst = std::max(worst, (palm_W - want).norm());
    travel = std::max(travel, (want - first).norm());
  }
  EXPECT_LT(worst, 0.001) << "the BVH's palm is off the timeline's by up to " << worst << " m";
  EXPECT_GT(travel, 0.1) << "the palm hardly moved: nothing was checked";

  // A frame between two ticks (20 ms apart in pursuit) blends them: its palm is near the midpoint of theirs.
  int between = 0;
  double worst_between = 0;
  for (std::size_t i = 0; i + 1 < timeline.rows.size(); ++i) {
    const long a = std::lround(timeline.Num(i, "t_s") / 0.01), b = std::lround(timeline.Num(i + 1, "t_s") / 0.01);
    if (b != a + 2) continue;
    const Eigen::Vector3d p = EndSites(bvh, bvh.motion.at(a + 1)).at(hand) / 100.0;
    Eigen::Vector3d mid = Eigen::Vector3d::Zero();
    for (std::size_t r : {i, i + 1}) mid += 0.5 * Eigen::Vector3d(timeline.Num(r, "hand_x"), timeline.Num(r, "hand_y"), timeline.Num(r, "hand_z"));
    worst_between = std::max(worst_between, (Eigen::Vector3d(p.z(), p.x(), p.y()) - mid).norm());
    ++between;
  }
  EXPECT_GT(between, 10);
  EXPECT_LT(worst_between, 0.005) << "an interpolated frame's palm is off by up to " << worst_between << " m";

  // Batch trials write it too, and their manifest hashes it.
  EXPECT_TRUE(fs::exists(root_ / "batch" / "trials" / "000000" / "motion.bvh"));
  const nlohmann::json manifest = nlohmann::json::parse(Slurp(root_ / "batch" / "manifest.json"));
  EXPECT_EQ(manifest.at("trials").at(0).at("files").at("motion.bvh").get<std::string>().size(), 64u);  // SHA-256
}

}  // namespace
