// The light mesh's preprocessing shared between processes (a distributed render): each one
// records a part of the view, searches a part of the needed points and computes a part of the
// values, and every one ends with what a single process computes alone. The processes are
// threads here, meeting at a barrier for each collective call, as MPI ranks meet in one.

#include <gtest/gtest.h>

#include <barrier>
#include <cmath>
#include <functional>
#include <optional>
#include <thread>

#include "accel/ray_tracer.h"
#include "lightmesh/lattice_use.h"
#include "lightmesh/light_mesh.h"
#include "lightmesh/quantisation.h"
#include "tests/lightmesh/test_scenes.h"

namespace lmm {
namespace {

// What the processes of one job share: a barrier and, per process, a pointer to what it offers
// in the collective call under way.
struct Job {
  explicit Job(int n) : size(n), barrier(n), offered(size_t(n)) {}
  int size;
  std::barrier<> barrier;
  std::vector<const void*> offered;
};

class ThreadShare final : public LightMeshShare {
 public:
  ThreadShare(Job& job, int rank) : job_(job), rank_(rank) {}

  // Equal numbers of items, not equal costs: any tiling must give the same mesh.
  std::pair<size_t, size_t> own_run(std::span<const double> costs) override {
    const size_t n = costs.size(), ranks = size_t(job_.size), r = size_t(rank_);
    runs.emplace_back(n * r / ranks, n * (r + 1) / ranks);
    return runs.back();
  }

  std::vector<uint64_t> gather_all(std::span<const uint64_t> words) override {
    std::vector<uint64_t> every;
    meet(&words, [&](const void* other) {
      const auto& w = *static_cast<const std::span<const uint64_t>*>(other);
      every.insert(every.end(), w.begin(), w.end());
    });
    return every;
  }

  void combine(std::span<uint16_t> codes, size_t columns, size_t first_row,
               size_t end_row) override {
    struct Rows {
      const uint16_t* data;
      size_t first, end;
    };
    const Rows mine{codes.data(), first_row * columns, end_row * columns};
    std::vector<uint16_t> filled(codes.begin(), codes.end());
    meet(&mine, [&](const void* other) {
      const Rows& r = *static_cast<const Rows*>(other);
      std::copy(r.data + r.first, r.data + r.end, filled.begin() + std::ptrdiff_t(r.first));
    });
    std::copy(filled.begin(), filled.end(), codes.begin());
    job_.barrier.arrive_and_wait();  // nobody writes codes while another still reads it
  }

  void sum(std::span<uint64_t> counts) override {
    const std::vector<uint64_t> mine(counts.begin(), counts.end());
    std::fill(counts.begin(), counts.end(), 0);
    meet(&mine, [&](const void* other) {
      const auto& o = *static_cast<const std::vector<uint64_t>*>(other);
      for (size_t i = 0; i < counts.size(); ++i) counts[i] += o[i];
    });
  }

  uint64_t max(uint64_t local) override {
    uint64_t largest = 0;
    meet(&local,
         [&](const void* o) { largest = std::max(largest, *static_cast<const uint64_t*>(o)); });
    return largest;
  }

  bool all(bool local) override {
    bool every = true;
    meet(&local, [&](const void* o) { every = every && *static_cast<const bool*>(o); });
    return every;
  }

  bool writes_shared_files() const override { return rank_ == 0; }

  std::vector<std::pair<size_t, size_t>> runs;  // every own_run() answer, in call order

 private:
  // Offers `mine`, visits every process's offer in process order, and waits until all have
  // visited (so `mine` may go out of scope).
  void meet(const void* mine, const std::function<void(const void*)>& visit) {
    job_.offered[size_t(rank_)] = mine;
    job_.barrier.arrive_and_wait();
    for (const void* other : job_.offered) visit(other);
    job_.barrier.arrive_and_wait();
  }

  Job& job_;
  int rank_;
};

// Runs body(rank, share) as `n` processes at once.
void run_processes(int n, const std::function<void(int, ThreadShare&)>& body) {
  Job job(n);
  std::vector<std::thread> threads;
  for (int rank = 0; rank < n; ++rank)
    threads.emplace_back([&, rank] {
      ThreadShare share(job, rank);
      body(rank, share);
    });
  for (std::thread& t : threads) t.join();
}

// lmtest::shadow_casters_scene, lit from two sides.
Scene casters_scene() {
  Scene scene = lmtest::shadow_casters_scene();
  lmtest::add_light(scene, {3, 2, 4});
  return scene;
}

// Shaded points of a "view": the floor and the tops of the quads, with shading normals that
// lean several ways so that the direction bins differ from point to point.
struct ViewSample {
  Vec3 position, side_normal, shading_normal;
};
std::vector<ViewSample> view_samples() {
  std::vector<ViewSample> out;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      const double x = -3.9 + 7.8 * i / 39.0, y = -3.9 + 7.8 * j / 39.0;
      const Vec3 lean{0.6 * std::sin(0.7 * i), 0.6 * std::cos(1.3 * j), 1.0};
      out.push_back({{x, y, 0.0}, {0, 0, 1}, normalize(lean)});
      if (x > 0.6 && x < 2.4 && y > -1.4 && y < 1.4)
        out.push_back({{x, y, 2.0}, {0, 0, 1}, {0, 0, 1}});
    }
  return out;
}

void expect_same_points(const LightMeshData& part, const LightMeshData& whole, int rank) {
  ASSERT_EQ(part.points.point_count(), whole.points.point_count()) << "rank " << rank;
  ASSERT_EQ(part.points.brick_count(), whole.points.brick_count()) << "rank " << rank;
  for (size_t b = 0; b < whole.points.brick_count(); ++b) {
    EXPECT_EQ(part.points.bricks()[b].key, whole.points.bricks()[b].key);
    EXPECT_EQ(part.points.bricks()[b].occupancy, whole.points.bricks()[b].occupancy);
  }
  EXPECT_EQ(part.sole, whole.sole) << "rank " << rank;
  ASSERT_EQ(part.surfaces.size(), whole.surfaces.size());
  for (size_t s = 0; s < whole.surfaces.size(); ++s)
    EXPECT_TRUE(part.surfaces[s] == whole.surfaces[s]) << "surface " << s;
}

class SharedPreprocessing : public ::testing::Test {
 protected:
  Scene scene = casters_scene();
  std::unique_ptr<RayTracer> tracer = make_brute_force_tracer(scene);
  Lattice lattice{0.1, 1.5};
};

TEST_F(SharedPreprocessing, TheWholeMeshIsOneProcesss) {
  const StraightTransmittanceSource source(scene, *tracer);
  LightMeshData whole = LightMesh::find_points(scene, lattice);
  compute_light_mesh_values(whole, source);
  ASSERT_GT(whole.points.brick_count(), 3u);
  for (int processes : {2, 3}) {
    std::vector<std::optional<LightMeshData>> parts(static_cast<size_t>(processes));
    std::vector<std::vector<std::pair<size_t, size_t>>> runs(static_cast<size_t>(processes));
    run_processes(processes, [&](int rank, ThreadShare& share) {
      LightMeshData d = LightMesh::find_points(scene, lattice, nullptr, {}, &share);
      compute_light_mesh_values(d, source, nullptr, {}, &share);
      parts[size_t(rank)].emplace(std::move(d));
      runs[size_t(rank)] = share.runs;
    });
    for (int rank = 0; rank < processes; ++rank) {
      const LightMeshData& part = *parts[size_t(rank)];
      expect_same_points(part, whole, rank);
      EXPECT_EQ(part.values, whole.values) << processes << " processes, rank " << rank;
      EXPECT_EQ(part.palette, whole.palette);
      EXPECT_EQ(part.stats.preprocessing_segments, whole.stats.preprocessing_segments);
    }
    // Two splits (search items, bricks), each tiled by the processes' runs in order.
    for (size_t call = 0; call < 2; ++call)
      for (int rank = 0; rank < processes; ++rank) {
        ASSERT_EQ(runs[size_t(rank)].size(), 2u);
        const size_t begin = runs[size_t(rank)][call].first;
        EXPECT_EQ(begin, rank == 0 ? 0 : runs[size_t(rank - 1)][call].second);
      }
    EXPECT_EQ(runs.back()[1].second, whole.points.brick_count());
    EXPECT_GT(runs.back()[0].second, runs.back()[0].first) << "the last process searched nothing";
  }
}

// Nearly every value distinct (more than a palette holds), with or without a bound: the
// coding falls back to fixed point, or to the logarithmic palette of the largest value.
class ContinuousSource final : public LatticeValueSource {
 public:
  explicit ContinuousSource(std::optional<double> bound) : bound_(bound) {}
  std::string mode() const override { return "continuous"; }
  std::optional<double> max_value() const override { return bound_; }
  uint64_t evaluate(std::span<const Vec3> points, size_t light,
                    std::span<float> out) const override {
    for (size_t k = 0; k < points.size(); ++k) {
      const Vec3& p = points[k];
      const double wave = 0.5 + 0.5 * std::sin(977.0 * p.x + 661.0 * p.y + 331.0 * p.z + light);
      out[k] = float(bound_ ? *bound_ * wave : 40.0 * (light + 1) * wave);
    }
    return points.size();
  }

 private:
  std::optional<double> bound_;
};

TEST_F(SharedPreprocessing, ContinuousValuesAreCodedAsOneProcessCodesThem) {
  const Lattice fine(0.05, 1.5);
  for (const std::optional<double> bound : {std::optional<double>(2.0), std::optional<double>()}) {
    const ContinuousSource source(bound);
    LightMeshData whole = LightMesh::find_points(scene, fine);
    compute_light_mesh_values(whole, source);
    ASSERT_GT(whole.points.point_count() * whole.light_count, kMaxPaletteSize);
    // Fixed point (no palette) with the bound, the logarithmic palette without.
    ASSERT_EQ(whole.palette.empty(), bound.has_value());
    run_processes(3, [&](int rank, ThreadShare& share) {
      LightMeshData d = LightMesh::find_points(scene, fine, nullptr, {}, &share);
      compute_light_mesh_values(d, source, nullptr, {}, &share);
      EXPECT_EQ(d.values, whole.values) << "rank " << rank;
      EXPECT_EQ(d.palette, whole.palette) << "rank " << rank;
      EXPECT_EQ(d.scale, whole.scale) << "rank " << rank;
    });
  }
}

TEST_F(SharedPreprocessing, AViewsPointsAreOneProcesss) {
  const std::vector<ViewSample> samples = view_samples();
  LatticeUse alone(lattice, scene.lights);
  for (const ViewSample& s : samples) alone.record(s.position, s.side_normal, s.shading_normal);
  const LatticeUse::Points whole = alone.take();
  const LightMeshData whole_points = LightMesh::find_points(scene, lattice, &whole.points);
  const LightMask whole_mask = whole.mask_for(whole_points.points);
  ASSERT_GT(whole.points.point_count(), 1000u);
  ASSERT_LT(whole_points.points.point_count(),
            LightMesh::find_points(scene, lattice).points.point_count());

  for (int processes : {2, 3}) {
    run_processes(processes, [&](int rank, ThreadShare& share) {
      // Each process records every processes-th sample, as its tiles of the view pass would.
      LatticeUse use(lattice, scene.lights);
      for (size_t i = size_t(rank); i < samples.size(); i += size_t(processes))
        use.record(samples[i].position, samples[i].side_normal, samples[i].shading_normal);
      const LatticeUse::Points used = use.take(&share);
      // No ASSERT before the last collective call: a process that left early would leave the
      // others waiting at the barrier.
      EXPECT_EQ(used.recorded, whole.recorded);
      EXPECT_EQ(used.points.point_count(), whole.points.point_count()) << "rank " << rank;
      EXPECT_EQ(used.directions, whole.directions) << "rank " << rank;
      const LightMeshData d = LightMesh::find_points(scene, lattice, &used.points, {}, &share);
      expect_same_points(d, whole_points, rank);
      const LightMask mask = used.mask_for(d.points, &share);
      EXPECT_EQ(mask.bits, whole_mask.bits) << "rank " << rank;
    });
  }
}

}  // namespace
}  // namespace lmm
