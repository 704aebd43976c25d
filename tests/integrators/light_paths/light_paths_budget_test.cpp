// The per-query seed budget (LightPathOptions::max_seeds_per_query): a hostile refracting mesh
// that puts many ray tubes over one receiver is cut at the budget, counted, and changes nothing
// below it.

#include <gtest/gtest.h>

#include <climits>
#include <vector>

#include "integrators/light_paths/light_paths.h"
#include "light_paths_support.h"

namespace lmm {
namespace {

using test::PathQuery;

// A faceted "Fresnel lens" as a non-manifold triangle soup: n x n small single-sided glass
// triangles over [-0.5, 0.5]^2 at height 3, each tilted so that the ray from the light through
// its centre refracts (entering the glass, never leaving it) straight at `focus`. Every facet's
// beam then holds the focus and the points near it: one query there has a path, and a tube to
// seed Newton from, per facet.
Scene fresnel_soup(int n, const Vec3& light, const Vec3& focus, double eta) {
  Scene scene = test::one_light_scene(light);
  TriangleMesh soup;
  soup.name = "soup";
  soup.material = test::add_glass(scene, 0.9, eta);
  const double spacing = 1.0 / n, size = 0.35 * spacing;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec3 centre{-0.5 + (i + 0.5) * spacing, 3.0, -0.5 + (j + 0.5) * spacing};
      const Vec3 in = normalize(centre - light), out = normalize(focus - centre);
      // Snell's law in vector form: in - eta * out is along the normal (against `in`: entering).
      const Vec3 normal = normalize(in - out * eta);
      Vec3 e1, e2;
      orthonormal_basis(normal, e1, e2);
      uint32_t first = 0;
      for (int corner = 0; corner < 3; ++corner) {
        const double a = 2.0 * kPi * corner / 3.0;
        const uint32_t v = soup.add_vertex(centre + (e1 * std::cos(a) + e2 * std::sin(a)) * size);
        if (corner == 0) first = v;
      }
      // Wound so that the geometric normal is `normal` (the entering side faces the light).
      const Vec3 winding = cross(soup.vertex(first + 1) - soup.vertex(first),
                                 soup.vertex(first + 2) - soup.vertex(first));
      if (dot(winding, normal) > 0.0)
        soup.indices.insert(soup.indices.end(), {first, first + 1, first + 2});
      else
        soup.indices.insert(soup.indices.end(), {first, first + 2, first + 1});
    }
  scene.meshes.push_back(std::move(soup));
  return scene;
}

struct Budget {
  std::vector<std::vector<LightPath>> paths;  // per receiver
  LightPathCounters counters;
};

Budget run(const Scene& scene, const std::vector<Vec3>& receivers, int max_seeds) {
  LightPathOptions options = test::grid(48);
  options.max_crossings = 1;
  options.max_seeds_per_query = max_seeds;
  PathQuery query(scene, options);
  Budget out;
  for (const Vec3& x : receivers) out.paths.push_back(query.at(x));
  out.counters = query.counters;
  return out;
}

void expect_same_paths(const Budget& a, const Budget& b) {
  ASSERT_EQ(a.paths.size(), b.paths.size());
  for (size_t r = 0; r < a.paths.size(); ++r) {
    ASSERT_EQ(a.paths[r].size(), b.paths[r].size()) << r;
    for (size_t i = 0; i < a.paths[r].size(); ++i) {
      const LightPath &p = a.paths[r][i], &q = b.paths[r][i];
      EXPECT_EQ(p.emission_direction, q.emission_direction) << r << " " << i;
      EXPECT_EQ(p.length, q.length) << r << " " << i;
      EXPECT_EQ(p.focusing, q.focusing) << r << " " << i;
      EXPECT_EQ(p.transmittance, q.transmittance) << r << " " << i;
    }
  }
}

TEST(LightPathBudget, ATriangleSoupOverOnePointIsCutAtTheBudget) {
  const int n = 8;
  const Vec3 light{0, 6, 0}, focus{0, 0, 0};
  const Scene scene = fresnel_soup(n, light, focus, 1.5);
  const std::vector<Vec3> receivers = {focus, {0.004, 0, -0.003}, {-0.002, 0.01, 0.004}};

  const Budget unlimited = run(scene, receivers, INT_MAX);
  EXPECT_EQ(unlimited.counters.truncated_queries, 0u);
  // The construction holds: (nearly) every facet sends a path to each receiver.
  for (const auto& paths : unlimited.paths)
    EXPECT_GE(test::refracted_count(paths), size_t(n * n) * 9 / 10);
  const uint64_t most = unlimited.counters.most_seeds_per_query;
  ASSERT_GE(most, uint64_t(n * n) * 9 / 10);

  // A small budget: every query is cut, and the work is bounded by it.
  const int small = 10;
  const Budget cut = run(scene, receivers, small);
  EXPECT_EQ(cut.counters.truncated_queries, receivers.size());
  EXPECT_EQ(cut.counters.most_seeds_per_query, uint64_t(small));
  EXPECT_LE(cut.counters.newton_solves, uint64_t(small) * cut.counters.queries);
  EXPECT_LT(cut.counters.traces * 4, unlimited.counters.traces);
  for (const auto& paths : cut.paths) {
    EXPECT_LE(test::refracted_count(paths), size_t(small));
    EXPECT_GT(test::refracted_count(paths), 0u);
    test::expect_sane(paths);
  }

  // A budget of exactly the largest seed count cuts nothing and finds the same paths bit for
  // bit; one less cuts the query that needed it.
  const Budget exact = run(scene, receivers, int(most));
  EXPECT_EQ(exact.counters.truncated_queries, 0u);
  expect_same_paths(exact, unlimited);
  const Budget one_less = run(scene, receivers, int(most) - 1);
  EXPECT_GE(one_less.counters.truncated_queries, 1u);
  EXPECT_EQ(one_less.counters.most_seeds_per_query, most - 1);
}

// 0 (the default) is a budget linear in the grid side; below 0 is refused.
TEST(LightPathBudget, TheDefaultBudgetFollowsTheGrid) {
  const Scene scene = fresnel_soup(2, {0, 6, 0}, {0, 0, 0}, 1.5);
  const std::unique_ptr<RayTracer> tracer = make_embree_tracer(scene);
  for (int resolution : {16, 128}) {
    const LightPathFinder finder(scene, *tracer, test::grid(resolution));
    EXPECT_EQ(finder.seed_budget(), kSeedsPerGridSide * resolution);
  }
  LightPathOptions options;
  options.max_seeds_per_query = 5;
  EXPECT_EQ(LightPathFinder(scene, *tracer, options).seed_budget(), 5);
  options.max_seeds_per_query = -1;
  EXPECT_THROW(LightPathFinder(scene, *tracer, options), UsageError);
}

}  // namespace
}  // namespace lmm
