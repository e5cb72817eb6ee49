#include "sim/build_info.h"

namespace eyecatch::sim {

const BuildInfo& GetBuildInfo() {
  static const BuildInfo info{EYECATCH_BUILD_VERSION, EYECATCH_BUILD_TYPE, EYECATCH_BUILD_COMPILER,
                              EYECATCH_BUILD_FLAGS};
  return info;
}

}  // namespace eyecatch::sim
