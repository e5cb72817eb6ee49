// Output that cannot be written: a full disk (a tiny tmpfs) and an unwritable directory (a read-only
// tmpfs, or a mode-0555 directory for a non-root user). Each gives a clear message naming the file, exit
// code 2, and no half-written file (no temporary left, no trial.json).

#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string err;
};

Result Catch(const fs::path& out, const fs::path& scratch) {
  const fs::path err = scratch / "stderr.txt";
  const std::string cmd = std::string(EYECATCH_EXE) + " catch --quiet --set output.plots=false --out " + out.string() +
                          " >/dev/null 2>" + err.string();
  const int status = std::system(cmd.c_str());
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
}

void ExpectNothingHalfWritten(const fs::path& out) {
  if (!fs::exists(out)) return;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << "temporary left: " << e.path();
  }
  EXPECT_FALSE(fs::exists(out / "trial.json")) << "a trial.json for a trial that could not be written";
}

class OutputFailure : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = fs::temp_directory_path() / ("eyecatch_disk_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(scratch_ / "mnt");
  }
  void TearDown() override {
    if (mounted_) ::umount2((scratch_ / "mnt").c_str(), MNT_DETACH);
    fs::permissions(scratch_, fs::perms::owner_all, fs::perm_options::add);
    std::error_code ec;
    fs::remove_all(scratch_, ec);
  }
  bool Mount(const char* options) {
    mounted_ = ::mount("tmpfs", (scratch_ / "mnt").c_str(), "tmpfs", 0, options) == 0;
    return mounted_;
  }
  fs::path scratch_;
  bool mounted_ = false;
};

TEST_F(OutputFailure, FullDiskIsAClearErrorWithNothingHalfWritten) {
  // 200 KiB: room for the directories and some eye frames, not for the whole trial.
  if (!Mount("size=200k")) GTEST_SKIP() << "cannot mount a tmpfs here (not root): disk-full case not run";
  const fs::path out = scratch_ / "mnt" / "trial";
  const Result r = Catch(out, scratch_);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(out.string()), std::string::npos) << "the message names the file: " << r.err;
  EXPECT_NE(r.err.find("cannot"), std::string::npos) << r.err;
  ExpectNothingHalfWritten(out);
}

TEST_F(OutputFailure, UnwritableDirectoryIsAClearError) {
  fs::path base;
  if (Mount("size=1m,mode=0755") && ::mount("tmpfs", (scratch_ / "mnt").c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr) == 0) {
    base = scratch_ / "mnt";  // read-only: even root cannot write
  } else if (::geteuid() != 0) {
    base = scratch_ / "locked";
    fs::create_directories(base);
    fs::permissions(base, fs::perms::owner_read | fs::perms::owner_exec, fs::perm_options::replace);
  } else {
    GTEST_SKIP() << "root without mount: no way to make a directory unwritable";
  }
  const fs::path out = base / "trial";
  const Result r = Catch(out, scratch_);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot create the output directory"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
