// Verification of a batch directory against its manifest (sim/batch.h): every hash the manifest holds
// is recomputed, and every file on disk must be one the manifest lists (or one of the few no hash
// covers, sim/internal/batch_layout.h), so that neither an edit nor an addition goes unnoticed.

#include <algorithm>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "sim/batch.h"
#include "sim/internal/batch_layout.h"
#include "sim/read_file.h"
#include "sim/sha256.h"

namespace eyecatch::sim {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

class Verifier {
 public:
  Verifier(const fs::path& dir, std::vector<std::string>* problems) : dir_(dir), problems_(problems) {}

  // One listed file: present, with the hash the manifest holds.
  void Check(const fs::path& p, const std::string& want_sha256) {
    ++checked_;
    if (!fs::exists(p)) {
      Report("missing: ", p);
    } else if (Sha256File(p.string()) != want_sha256) {
      Report("changed: ", p);
    }
  }

  // Every file under the trial directory `root` (recursively) must be in `listed` (paths relative to
  // root) or be one no hash covers.
  void ReportUnlisted(const fs::path& root, const std::set<std::string>& listed) {
    for (const auto& e : fs::recursive_directory_iterator(root)) {
      if (e.is_directory()) continue;
      const std::string rel = fs::relative(e.path(), root).generic_string();
      if (!internal::IsUnhashedTrialFile(rel) && !listed.count(rel)) Report("not in the manifest: ", e.path());
    }
  }

  void Report(const char* what, const fs::path& p) {
    problems_->push_back(what + fs::relative(p, dir_).generic_string());
  }

  int checked() const { return checked_; }

 private:
  fs::path dir_;
  std::vector<std::string>* problems_;
  int checked_ = 0;
};

// The manifest's key `key` as an object, or an InputError naming the manifest and the key.
const ordered_json& ObjectAt(const ordered_json& j, const char* key, const fs::path& manifest) {
  if (!j.is_object() || !j.contains(key) || !(j[key].is_object() || j[key].is_array())) {
    throw InputError(manifest.string(), key, "missing or not an object: not a manifest eyecatch writes");
  }
  return j[key];
}

// A file's hash as the manifest holds it (64 hex digits), or an InputError naming the file.
std::string HashAt(const ordered_json& sha, const std::string& file, const fs::path& manifest) {
  if (!sha.is_string()) throw InputError(manifest.string(), file, "the sha256 is not a string");
  return sha.get<std::string>();
}

}  // namespace

bool VerifyBatch(const std::string& dir_text, std::vector<std::string>* problems, int* files_checked) {
  const fs::path dir(dir_text), manifest_path = dir / "manifest.json";
  if (!fs::exists(manifest_path)) throw InputError(dir_text, "", "not a batch directory (no manifest.json)");
  const ordered_json manifest = ReadJsonFile(manifest_path);
  Verifier v(dir, problems);

  std::set<std::string> listed_trials;
  for (const auto& t : ObjectAt(manifest, "trials", manifest_path)) {
    if (!t.contains("index") || !t["index"].is_number_integer()) {
      throw InputError(manifest_path.string(), "trials[].index", "missing or not an integer");
    }
    const std::string name = internal::TrialName(t["index"].get<int>());
    listed_trials.insert(name);
    const fs::path trial_dir = dir / "trials" / name;
    std::set<std::string> listed;
    for (const auto& [file, sha] : ObjectAt(t, "files", manifest_path).items()) {
      listed.insert(file);
      v.Check(trial_dir / file, HashAt(sha, name + "/" + file, manifest_path));
    }
    if (fs::is_directory(trial_dir)) v.ReportUnlisted(trial_dir, listed);
  }

  std::set<std::string> listed_top;
  for (const auto& [file, sha] : ObjectAt(manifest, "files", manifest_path).items()) {
    listed_top.insert(file);
    v.Check(dir / file, HashAt(sha, file, manifest_path));
  }
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const bool unhashed = std::find(internal::kUnhashedIndexFiles.begin(), internal::kUnhashedIndexFiles.end(),
                                    name) != internal::kUnhashedIndexFiles.end();
    if (name == "trials" && e.is_directory()) continue;
    if (!unhashed && !listed_top.count(name)) v.Report("not in the manifest: ", e.path());
  }

  // Trial directories the manifest does not list (a partial one is an interrupted run's, not a result).
  if (fs::is_directory(dir / "trials")) {
    for (const auto& e : fs::directory_iterator(dir / "trials")) {
      const std::string name = e.path().filename().string();
      if (name.find(".partial") != std::string::npos) continue;
      if (!listed_trials.count(name)) v.Report("not in the manifest: ", e.path());
    }
  }
  if (files_checked) *files_checked = v.checked();
  return problems->empty();
}

}  // namespace eyecatch::sim
