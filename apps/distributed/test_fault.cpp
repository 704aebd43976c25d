#include <csignal>
#include <cstdlib>
#include <string>

#include "apps/distributed/distributed_render.h"
#include "core/error.h"

namespace lmm {

void DistributedRender::fail_if_test_fault() const {
  const char* rank = std::getenv("LMM_TEST_FAIL_RANK");
  if (rank && *rank && std::to_string(rank_) == rank)
    throw Error("test fault (LMM_TEST_FAIL_RANK=" + std::string(rank) +
                ") after loading the scene");
}

void DistributedRender::die_if_test_kill() const {
  const char* rank = std::getenv("LMM_TEST_KILL_RANK");
  if (rank && *rank && std::to_string(rank_) == rank) std::raise(SIGKILL);
}

}  // namespace lmm
