#include "tools/eyecatch/data_dir.h"

namespace eyecatch::tools {

namespace fs = std::filesystem;

fs::path DataDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return exe.parent_path().parent_path() / "share" / "eyecatch";
}

fs::path DefaultGoldenDir() {
  const fs::path source_tree = "tests/golden";
  std::error_code ec;
  if (fs::is_directory(source_tree, ec)) return source_tree;
  const fs::path data = DataDir();
  if (!data.empty() && fs::is_directory(data / "golden", ec)) return data / "golden";
  return source_tree;
}

}  // namespace eyecatch::tools
