#pragma once
// What built this program: recorded in batch manifests so results can be traced to their build.

#include <string>

namespace eyecatch::sim {

struct BuildInfo {
  std::string version;     // the project version
  std::string build_type;  // Release, Debug, ...
  std::string compiler;    // "GNU 12.2.0"
  std::string flags;       // the C++ flags of the build type
};

const BuildInfo& GetBuildInfo();

}  // namespace eyecatch::sim
