// The MPI side of a distributed render: which process computes which bricks and tiles, and the
// messages that bring their results together.
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <string>
#include <type_traits>
#include <vector>

#include "apps/distributed/distributed_render.h"
#include "core/error.h"
#include "core/stats.h"
#include "lightmesh/light_mesh.h"

namespace lmm {

namespace {

void check(int status, const char* what) {
  if (status != MPI_SUCCESS) throw Error(std::string("MPI: ") + what + " failed");
}

int as_count(size_t n, const char* what) {
  if (n > size_t(std::numeric_limits<int>::max()))
    throw Error(std::string("MPI: ") + what + " is too large for one message");
  return int(n);
}

// An MPI launcher's environment: Open MPI's, or a PMI/PMIx one (MPICH, Slurm's srun).
bool started_by_mpi_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name)) return true;
  return false;
}

// What one process did, gathered on process 0 for the stats.
struct ProcessRecord {
  double bvh_build_s = 0.0;
  double preprocess_s = 0.0;
  double render_s = 0.0;
  double gather_s = 0.0;
  uint64_t tiles = 0;
  uint64_t messages = 0;    // collective calls this process took part in
  uint64_t bytes_sent = 0;  // its own values and pixels
  uint64_t bytes_received = 0;
};

class MpiRender final : public DistributedRender, public LightMeshShare {
 public:
  MpiRender(int rank, int size) : DistributedRender(rank, size) {}
  ~MpiRender() override { MPI_Finalize(); }

  [[noreturn]] void abort(const std::string& cause) override {
    std::fprintf(stderr, "lmm: error: rank %d of %d: %s\n", rank(), size(), cause.c_str());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
    std::_Exit(1);
  }

  // RenderDistribution
  LightMeshShare* light_mesh_share() override { return this; }

  // Neighbouring tiles cost about the same, so dealing them out in turn balances the processes
  // without a cost estimate, and the assignment is fixed by the tile count alone.
  bool renders_tile(size_t tile) const override { return tile % size_t(size()) == size_t(rank()); }

  void gather(TileRenderResult& result, std::span<const PixelRect> tiles) override {
    die_if_test_kill();
    const Timer timer;
    record_.render_s = result.seconds;
    for (size_t t = 0; t < tiles.size(); ++t) record_.tiles += renders_tile(t);
    gather_counters(result.counters);
    if (!result.image.empty()) gather_pixels(result.image, tiles);
    record_.gather_s = timer.seconds();
  }

  void record(const RenderJobResult& job, Stats& stats) override {
    record_.bvh_build_s = job.build_seconds;
    record_.preprocess_s = job.prepare_seconds;
    static_assert(std::is_trivially_copyable_v<ProcessRecord>);
    std::vector<ProcessRecord> all(writes_outputs() ? size_t(size()) : 0);
    check(MPI_Gather(&record_, sizeof(ProcessRecord), MPI_BYTE, all.data(), sizeof(ProcessRecord),
                     MPI_BYTE, 0, MPI_COMM_WORLD),
          "gathering the process records");
    if (!writes_outputs()) return;
    Stats& section = stats.section("distributed");
    section.set("ranks", int64_t(size()));
    double slowest = 0.0, total = 0.0;
    uint64_t messages = 0, bytes = 0;
    for (size_t r = 0; r < all.size(); ++r) {
      const ProcessRecord& p = all[r];
      Stats& rank = section.section("rank_" + std::to_string(r));
      rank.set("bvh_build_s", p.bvh_build_s);
      rank.set("preprocess_s", p.preprocess_s);
      rank.set("render_s", p.render_s);
      rank.set("gather_s", p.gather_s);
      rank.set("tiles", p.tiles);
      rank.set("messages", p.messages);
      rank.set("bytes_sent", p.bytes_sent);
      rank.set("bytes_received", p.bytes_received);
      slowest = std::max(slowest, p.render_s);
      total += p.render_s;
      messages += p.messages;
      bytes += p.bytes_sent;
    }
    // 1 when every process rendered for as long as the slowest did.
    section.set("render_balance", slowest > 0 ? total / (slowest * double(all.size())) : 1.0);
    section.set("messages", messages);
    section.set("bytes_moved", bytes);
  }

  // LightMeshShare: contiguous runs of items (bricks, search items) of about equal cost, in order.
  std::pair<size_t, size_t> own_run(std::span<const double> costs) override {
    std::vector<double> prefix(costs.size() + 1, 0.0);
    std::partial_sum(costs.begin(), costs.end(), prefix.begin() + 1);
    const double total = prefix.back();
    const auto boundary = [&](int r) -> size_t {
      if (r == 0) return 0;
      if (r == size()) return costs.size();
      const double target = total * double(r) / double(size());
      return size_t(std::lower_bound(prefix.begin(), prefix.end() - 1, target) - prefix.begin());
    };
    return {boundary(rank()), std::max(boundary(rank()), boundary(rank() + 1))};
  }

  void combine(std::span<uint16_t> codes, size_t columns, size_t first_row,
               size_t end_row) override {
    if (columns == 0) return;
    const uint64_t own[2] = {first_row, end_row};
    std::vector<uint64_t> runs(2 * size_t(size()));
    check(MPI_Allgather(own, 2, MPI_UINT64_T, runs.data(), 2, MPI_UINT64_T, MPI_COMM_WORLD),
          "exchanging the light mesh's brick runs");
    const size_t ranks = static_cast<size_t>(size());
    std::vector<int> counts(ranks), offsets(ranks);
    for (size_t r = 0; r < counts.size(); ++r) {
      offsets[r] = as_count(runs[2 * r], "the light mesh");
      counts[r] = as_count(runs[2 * r + 1] - runs[2 * r], "the light mesh");
    }
    // A row of values per point, so that the counts stay small.
    MPI_Datatype row;
    check(MPI_Type_contiguous(as_count(columns, "a light mesh row"), MPI_UINT16_T, &row),
          "making the row type");
    MPI_Type_commit(&row);
    const int status = MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, codes.data(),
                                      counts.data(), offsets.data(), row, MPI_COMM_WORLD);
    MPI_Type_free(&row);
    check(status, "combining the light mesh's values");
    const uint64_t row_bytes = columns * sizeof(uint16_t);
    record_.messages += 2;
    record_.bytes_sent += (end_row - first_row) * row_bytes;
    record_.bytes_received += (codes.size() / columns - (end_row - first_row)) * row_bytes;
  }

  std::vector<uint64_t> gather_all(std::span<const uint64_t> words) override {
    const int ranks = size();
    const int mine = as_count(words.size(), "a process's share");
    std::vector<int> counts(static_cast<size_t>(ranks));
    std::vector<int> offsets(static_cast<size_t>(ranks));
    check(MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
          "exchanging the sizes of the processes' shares");
    size_t total = 0;
    for (size_t r = 0; r < counts.size(); ++r) {
      offsets[r] = as_count(total, "the processes' shares");
      total += size_t(counts[r]);
    }
    std::vector<uint64_t> every(total);
    check(MPI_Allgatherv(words.data(), mine, MPI_UINT64_T, every.data(), counts.data(),
                         offsets.data(), MPI_UINT64_T, MPI_COMM_WORLD),
          "exchanging the processes' shares");
    record_.messages += 2;
    record_.bytes_sent += words.size() * sizeof(uint64_t);
    record_.bytes_received += (total - words.size()) * sizeof(uint64_t);
    return every;
  }

  void sum(std::span<uint64_t> counts) override {
    check(MPI_Allreduce(MPI_IN_PLACE, counts.data(), as_count(counts.size(), "a sum"), MPI_UINT64_T,
                        MPI_SUM, MPI_COMM_WORLD),
          "a sum");
    ++record_.messages;
  }

  uint64_t max(uint64_t local) override {
    uint64_t largest = 0;
    check(MPI_Allreduce(&local, &largest, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD), "a maximum");
    ++record_.messages;
    return largest;
  }

  bool all(bool local) override {
    int mine = local ? 1 : 0, every = 0;
    check(MPI_Allreduce(&mine, &every, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD), "an agreement");
    ++record_.messages;
    return every != 0;
  }

  bool writes_shared_files() const override { return writes_outputs(); }

 private:
  // The counters are integers (and one maximum), so adding them in any order gives one process's.
  void gather_counters(RenderCounters& counters) {
    static_assert(std::is_trivially_copyable_v<RenderCounters>);
    std::vector<RenderCounters> all(writes_outputs() ? size_t(size()) : 0);
    check(MPI_Gather(&counters, sizeof(RenderCounters), MPI_BYTE, all.data(),
                     sizeof(RenderCounters), MPI_BYTE, 0, MPI_COMM_WORLD),
          "gathering the counters");
    ++record_.messages;
    record_.bytes_sent += rank() == 0 ? 0 : sizeof(RenderCounters);
    if (!writes_outputs()) return;
    counters = {};
    for (const RenderCounters& c : all) counters.add(c);
  }

  // Every plane's pixels of a process's tiles, in tile order, plane by plane.
  template <class Visit>
  static void for_each_span(Image& image, std::span<const PixelRect> tiles, int owner, int ranks,
                            Visit&& visit) {
    const int x_origin = tiles.empty() ? 0 : tiles.front().x0;
    const int y_origin = tiles.empty() ? 0 : tiles.front().y0;
    std::vector<ImagePlane*> planes{&image.beauty()};
    for (const ImagePlane& p : image.planes()) planes.push_back(&image.plane(p.name()));
    for (ImagePlane* plane : planes)
      for (size_t t = size_t(owner); t < tiles.size(); t += size_t(ranks)) {
        const PixelRect& r = tiles[t];
        for (int y = r.y0; y < r.y1; ++y) {
          const std::span<float> row = plane->pixel(r.x0 - x_origin, y - y_origin);
          visit(row.data(), size_t(r.width()) * size_t(plane->channels()));
        }
      }
  }

  // Rank 0's own pixels stay where they are in its image; the others' are packed tile by tile.
  void gather_pixels(Image& image, std::span<const PixelRect> tiles) {
    const auto count_of = [&](int r) {
      size_t n = 0;
      for_each_span(image, tiles, r, size(), [&](float*, size_t k) { n += k; });
      return n;
    };
    std::vector<float> mine;
    if (!writes_outputs()) {
      mine.reserve(count_of(rank()));
      for_each_span(image, tiles, rank(), size(),
                    [&](float* data, size_t n) { mine.insert(mine.end(), data, data + n); });
    }
    std::vector<int> counts, offsets;
    std::vector<float> all;
    if (writes_outputs()) {
      size_t total = 0;
      for (int r = 0; r < size(); ++r) {
        const size_t n = r == rank() ? 0 : count_of(r);
        counts.push_back(as_count(n, "the image"));
        offsets.push_back(as_count(total, "the image"));
        total += n;
      }
      all.resize(total);
    }
    check(MPI_Gatherv(mine.data(), as_count(mine.size(), "the image"), MPI_FLOAT, all.data(),
                      counts.data(), offsets.data(), MPI_FLOAT, 0, MPI_COMM_WORLD),
          "gathering the pixels");
    ++record_.messages;
    if (!writes_outputs()) {
      record_.bytes_sent += mine.size() * sizeof(float);
      return;
    }
    record_.bytes_received += all.size() * sizeof(float);
    for (int r = 1; r < size(); ++r) {
      const float* from = all.data() + offsets[size_t(r)];
      for_each_span(image, tiles, r, size(), [&](float* data, size_t n) {
        std::copy(from, from + n, data);
        from += n;
      });
    }
  }

  ProcessRecord record_;
};

}  // namespace

std::unique_ptr<DistributedRender> join_distributed_render() {
  if (!started_by_mpi_launcher()) return nullptr;
  // TBB's threads never call MPI: only the main thread does.
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return std::make_unique<MpiRender>(rank, size);
}

}  // namespace lmm
