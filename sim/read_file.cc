#include "sim/read_file.h"

#include <fstream>
#include <sstream>

#include "core/error.h"

namespace eyecatch::sim {

std::string ReadFileText(const std::filesystem::path& path, const std::string& if_missing) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", if_missing);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::ordered_json ReadJsonFile(const std::filesystem::path& path, const std::string& if_missing) {
  const std::string text = ReadFileText(path, if_missing);
  try {
    return nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::ordered_json::exception& e) {
    throw InputError(path.string(), "", std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace eyecatch::sim
