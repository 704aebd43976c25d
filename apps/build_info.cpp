#include "apps/build_info.h"

#include "lmm_build_commit.h"
#include "lmm_build_config.h"

namespace lmm {

const BuildInfo& build_info() {
  static const BuildInfo info{LMM_BUILD_VERSION, LMM_BUILD_COMMIT, LMM_BUILD_TYPE,
                              LMM_BUILD_COMPILER, LMM_BUILD_FLAGS};
  return info;
}

}  // namespace lmm
