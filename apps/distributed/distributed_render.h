#pragma once
// lmm render across the processes of an MPI job (mpirun -np N build/lmm render ...): every
// process loads the scene and builds its own BVH, the light mesh's bricks and the image's tiles
// are split between them, and process 0 gathers the pixels and writes the outputs. The image
// and the counters are those of one process (docs/distributed.md).

#include <memory>
#include <string>

#include "integrators/render_job.h"

namespace lmm {

class DistributedRender : public RenderDistribution {
 public:
  int rank() const { return rank_; }
  int size() const { return size_; }
  // The one process that writes the image, the preview, the stats and the cache, and prints.
  bool writes_outputs() const { return rank_ == 0; }
  // Ends the whole job from this process: one line on stderr naming it and the cause, then every
  // process stops with a non-zero exit (nothing more is written).
  [[noreturn]] virtual void abort(const std::string& cause) = 0;
  // The test-only fault hook: throws when LMM_TEST_FAIL_RANK names this process.
  void fail_if_test_fault() const;
  // The other test-only hook: SIGKILL to this process, once its tiles are rendered and before
  // they are gathered, when LMM_TEST_KILL_RANK names it (a node lost mid-render).
  void die_if_test_kill() const;

 protected:
  DistributedRender(int rank, int size) : rank_(rank), size_(size) {}

 private:
  int rank_, size_;
};

// The MPI job this process belongs to when an MPI launcher started it and lmm was built with MPI;
// null otherwise (the render is then the single process's of old). Lives until the process ends
// the job (MPI_Finalize on destruction).
std::unique_ptr<DistributedRender> join_distributed_render();

}  // namespace lmm
