// lmm built without MPI: every render is one process's.
#include "apps/distributed/distributed_render.h"

namespace lmm {

std::unique_ptr<DistributedRender> join_distributed_render() { return nullptr; }

}  // namespace lmm
