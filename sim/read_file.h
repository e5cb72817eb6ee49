#pragma once
// Whole-file reads with the errors a user can act on: a missing or unreadable file, or JSON that does
// not parse, throws InputError naming the path (the write side is sim/atomic_file.h).

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace eyecatch::sim {

// `if_missing` is the message when the file cannot be opened (e.g. how to create it).
std::string ReadFileText(const std::filesystem::path& path, const std::string& if_missing = "cannot read");
nlohmann::ordered_json ReadJsonFile(const std::filesystem::path& path, const std::string& if_missing = "cannot read");

}  // namespace eyecatch::sim
