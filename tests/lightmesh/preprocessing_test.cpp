// Lattice values (formula 4 in straight mode), their quantisation and the pluggable source.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <random>

#include "accel/ray_tracer.h"
#include "core/error.h"
#include "lightmesh/light_mesh.h"
#include "lightmesh/quantisation.h"
#include "tests/lightmesh/test_scenes.h"

namespace lmm {
namespace {

class Preprocessing : public ::testing::Test {
 protected:
  Scene scene = lmtest::shadow_casters_scene();
  std::unique_ptr<RayTracer> tracer = make_brute_force_tracer(scene);
  Lattice lattice{0.1, 1.5};

  LightMesh build() const {
    StraightTransmittanceSource source(scene, *tracer);
    return LightMesh::build(scene, lattice, source);
  }
  // The value of the stored lattice point nearest to `near`.
  static double stored_value(const LightMesh& mesh, const Vec3& near) {
    const Lattice& l = mesh.lattice();
    const Vec3 t = (near - l.origin()) / l.step();
    const LatticeCoord k{int32_t(std::lround(t.x)), int32_t(std::lround(t.y)),
                         int32_t(std::lround(t.z))};
    const uint32_t i = mesh.points().find(k);
    EXPECT_NE(i, SparseLattice::kAbsent) << near.x << " " << near.y << " " << near.z;
    return i == SparseLattice::kAbsent ? NAN : mesh.value(i, 0);
  }
};

TEST_F(Preprocessing, ValuesAreStraightSegmentTransmittance) {
  const LightMesh mesh = build();
  // Straight mode has a handful of distinct values: the palette coding stores them exactly.
  ASSERT_TRUE(mesh.palette_coded());
  const double eps = 1e-7;  // float storage of kt products
  // Near (-2, 0, 0.1): the light's segment crosses the kt 0.6 quad once.
  EXPECT_NEAR(stored_value(mesh, {-2, 0, 0.1}), 0.6, eps);
  // Near (2, 0, 0.1): behind the opaque quad.
  EXPECT_EQ(stored_value(mesh, {2, 0, 0.1}), 0.0);
  // Near (0, -3.3, 0.1): through the kt 0.7 sphere, two crossings.
  EXPECT_NEAR(stored_value(mesh, {0, -3.3, 0.1}), 0.7 * 0.7, eps);
  // Near (0, 3, 0.1): free, stored as exactly 1.
  EXPECT_EQ(stored_value(mesh, {0, 3, 0.1}), 1.0);
  // Near (0, 3, -0.05): under the floor.
  EXPECT_EQ(stored_value(mesh, {0, 3, -0.05}), 0.0);
  // Every value of a point above the floor and away from the casters' shadows is exactly 1.
  mesh.points().for_each_point([&](uint32_t i, const LatticeCoord& k) {
    const Vec3 x = lattice.point(k);
    if (x.z > 0 && x.y > 2.5) {
      ASSERT_EQ(mesh.value(i, 0), 1.0) << x.x << " " << x.y;
    }
  });

  const LightMeshStats& s = mesh.stats();
  EXPECT_EQ(s.needed_points, mesh.point_count());
  EXPECT_EQ(s.preprocessing_segments, mesh.point_count() * scene.lights.size());
  EXPECT_GT(s.dense_points, s.needed_points);
  EXPECT_GE(s.bytes, mesh.point_count() * scene.lights.size() * sizeof(uint16_t));
  EXPECT_GE(s.preprocessing_seconds, 0.0);
}

// Every stored value equals the tracer's transmittance within the quantisation bound.
TEST_F(Preprocessing, EveryValueMatchesTheTracer) {
  const LightMesh mesh = build();
  const Vec3 light = scene.lights[0].position;
  size_t partial = 0;
  mesh.points().for_each_point([&](uint32_t i, const LatticeCoord& k) {
    const double t = tracer->transmittance(Segment{light, lattice.point(k)});
    ASSERT_NEAR(mesh.value(i, 0), t, quantisation_error_bound(1.0) + 1e-7);
    partial += t > 0.0 && t < 1.0;
  });
  EXPECT_GT(partial, 1000u);
  EXPECT_EQ(mesh.value_scale(0), 1.0);
}

TEST_F(Preprocessing, SameValuesWithOneThreadOrMany) {
  const LightMesh many = build();
  const LightMesh one = [&] {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    return build();
  }();
  EXPECT_TRUE(one.data().values == many.data().values);
  EXPECT_TRUE(one.data().sole == many.data().sole);
}

TEST(Quantisation, ExactForZeroAndOneAndBoundedOtherwise) {
  EXPECT_EQ(quantise(0.0, 1.0), 0);
  EXPECT_EQ(quantise(1.0, 1.0), 65535);
  EXPECT_EQ(dequantise(0, 1.0), 0.0);
  EXPECT_EQ(dequantise(65535, 1.0), 1.0);
  const double bound = quantisation_error_bound(1.0);
  EXPECT_LE(bound, 7.63e-6);
  double worst = 0.0;
  // Products of kt as the straight mode produces them, and a fine sweep of [0, 1].
  for (double kt = 0.05; kt < 1.0; kt += 0.05)
    for (int n = 1; n <= 6; ++n) {
      const double v = std::pow(kt, n);
      worst = std::max(worst, std::abs(dequantise(quantise(v, 1.0), 1.0) - v));
    }
  for (int i = 0; i <= 1000000; ++i) {
    const double v = i / 1e6;
    worst = std::max(worst, std::abs(dequantise(quantise(v, 1.0), 1.0) - v));
  }
  EXPECT_LE(worst, bound * (1 + 1e-9));
  EXPECT_GT(worst, bound * 0.99);  // the bound is tight: the sweep gets close to it
  // With a scale (values > 1, refracted mode) the bound scales with it.
  const double s = 3.25;
  for (int i = 0; i <= 100000; ++i) {
    const double v = s * i / 1e5;
    ASSERT_LE(std::abs(dequantise(quantise(v, s), s) - v),
              quantisation_error_bound(s) * (1 + 1e-9));
  }
}

// A source without a known bound, with values above 1 like the refracted mode's sums.
class SyntheticSource final : public LatticeValueSource {
 public:
  explicit SyntheticSource(float poison = 0.0f) : poison_(poison) {}
  std::string mode() const override { return "synthetic"; }
  std::optional<double> max_value() const override { return std::nullopt; }
  uint64_t evaluate(std::span<const Vec3> points, size_t light,
                    std::span<float> out) const override {
    for (size_t k = 0; k < points.size(); ++k) out[k] = float(expected(points[k], light));
    if (poison_ != 0.0f && !points.empty()) out[0] = poison_;
    return 2 * points.size();
  }
  static double expected(const Vec3& p, size_t light) {
    // The fast term makes nearly every point's value distinct (more than a palette holds).
    return (light + 1) * (1.0 + std::sin(3.0 * p.x + p.y) * std::cos(2.0 * p.z)) +
           0.01 * (1.0 + std::sin(977.0 * p.x + 661.0 * p.y + 331.0 * p.z));
  }

 private:
  float poison_;
};

// A bounded source with a given number of distinct values in [0, 1]: its block palettes hold a
// few (coded by counting the entries below), more than 8 (by binary search) or more than the 16
// the gathering keeps before its hash set. Every stored value is the source's, exactly.
class FewValues final : public LatticeValueSource {
 public:
  explicit FewValues(int distinct) : distinct_(distinct) {}
  std::string mode() const override { return "few values"; }
  std::optional<double> max_value() const override { return 1.0; }
  uint64_t evaluate(std::span<const Vec3> points, size_t light,
                    std::span<float> out) const override {
    for (size_t k = 0; k < points.size(); ++k) out[k] = value(points[k], light);
    return 0;
  }
  float value(const Vec3& p, size_t light) const {
    const double phase = std::sin(97.0 * p.x + 61.0 * p.y + 37.0 * p.z + double(light));
    const int q = int(std::floor((phase + 1.0) * 0.5 * distinct_)) % distinct_;
    // -0.0 for the first: stored as the palette's +0.
    return q == 0 ? -0.0f : float(q) / float(distinct_ - 1);
  }

 private:
  int distinct_;
};

TEST(PluggableSource, BoundedValuesAreStoredExactlyWhateverTheirPaletteSize) {
  Scene scene = lmtest::floor_and_two_spheres(2);
  const Lattice lattice(0.08, 1.5);
  for (int distinct : {2, 5, 8, 9, 16, 17, 40}) {
    const FewValues source(distinct);
    const LightMesh mesh = LightMesh::build(scene, lattice, source);
    ASSERT_TRUE(mesh.palette_coded()) << distinct;
    EXPECT_EQ(mesh.data().palette.size(), size_t(distinct)) << distinct;
    // A (point, light) the light mask skips (the light behind every surface near the point)
    // keeps a 0.
    size_t wrong = 0, stored = 0;
    ASSERT_GE(mesh.light_count(), 2u);
    mesh.points().for_each_point([&](uint32_t i, const LatticeCoord& k) {
      for (size_t light = 0; light < mesh.light_count(); ++light) {
        const double v = mesh.value(i, light);
        const double want = double(source.value(lattice.point(k), light));
        if (v == want)
          ++stored;
        else if (v != 0.0)
          ++wrong;
      }
    });
    EXPECT_EQ(wrong, 0u) << distinct;
    EXPECT_GT(stored, mesh.light_count() * mesh.point_count() / 2) << distinct;
  }
}

// Continuous values, more distinct ones than a palette holds, without a bound: the logarithmic
// palette, whose error is relative to each value, so that small values beside a large maximum
// (the lit floor beside a caustic) keep their precision. Fixed point scaled by the maximum fails
// the check below wherever a value is small beside its light's maximum.
TEST(PluggableSource, ContinuousValuesHaveABoundedRelativeError) {
  Scene scene = lmtest::floor_and_two_spheres(2);
  const Lattice lattice(0.05, 1.5);
  const LightMesh mesh = LightMesh::build(scene, lattice, SyntheticSource());
  ASSERT_TRUE(mesh.palette_coded());
  ASSERT_EQ(mesh.data().palette.size(), kMaxPaletteSize);
  ASSERT_EQ(mesh.light_count(), 2u);
  const double bound = logarithmic_error_bound();
  EXPECT_LT(bound, 1.8e-4);
  double worst = 0.0;
  mesh.points().for_each_point([&](uint32_t i, const LatticeCoord& k) {
    for (size_t light = 0; light < 2; ++light) {
      const double v = double(float(SyntheticSource::expected(lattice.point(k), light)));
      ASSERT_GT(v, 0.0);
      worst = std::max(worst, std::abs(mesh.value(i, light) - v) / v);
    }
  });
  EXPECT_LE(worst, bound * (1 + 1e-6));
  EXPECT_EQ(mesh.stats().preprocessing_segments, 2 * 2 * mesh.point_count());
}

TEST(Quantisation, LogarithmicPaletteIsExactAtZeroOneAndItsTopAndRelativeElsewhere) {
  for (double largest : {0.3, 1.0, 360.0, 1e4}) {
    const std::vector<float> palette = logarithmic_palette(largest);
    EXPECT_EQ(palette[logarithmic_code(0.0f, palette)], 0.0f);
    EXPECT_EQ(palette[logarithmic_code(1.0f, palette)], 1.0f) << largest;
    EXPECT_GE(double(palette.back()), largest * (1 - 1e-7));
    EXPECT_LT(double(palette.back()), std::max(1.0, largest) * 1.001);
    // Values down to 2^-20 of the largest, each with a relative error within the bound.
    double worst = 0.0;
    for (double v = largest; v > largest * 1e-6; v *= 0.9993) {
      const float f = float(v);
      worst = std::max(worst, std::abs(double(palette[logarithmic_code(f, palette)]) - f) / f);
    }
    EXPECT_LE(worst, logarithmic_error_bound() * (1 + 1e-6)) << largest;
    EXPECT_GT(worst, logarithmic_error_bound() * 0.9) << largest;  // the bound is tight
  }
}

// A source with several values per (point, light): each channel is its own column with its own
// scale, and interpolation averages every column.
TEST(PluggableSource, ChannelsAreStoredAndAveragedPerColumn) {
  class ThreeChannels final : public LatticeValueSource {
   public:
    std::string mode() const override { return "three channels"; }
    std::optional<double> max_value() const override { return std::nullopt; }
    size_t channels() const override { return 3; }
    uint64_t evaluate(std::span<const Vec3> points, size_t light,
                      std::span<float> out) const override {
      EXPECT_EQ(out.size(), 3 * points.size());
      for (size_t k = 0; k < points.size(); ++k)
        for (size_t c = 0; c < 3; ++c) out[3 * k + c] = float(value(points[k], light, c));
      return points.size();
    }
    static double value(const Vec3& p, size_t light, size_t c) {
      return double(c + 1) * SyntheticSource::expected(p, light) + double(10 * light);
    }
  };
  Scene scene = lmtest::floor_and_two_spheres(2);
  const Lattice lattice(0.05, 1.5);
  const LightMesh mesh = LightMesh::build(scene, lattice, ThreeChannels());
  ASSERT_EQ(mesh.light_count(), 2u);
  ASSERT_EQ(mesh.channels(), 3u);
  ASSERT_EQ(mesh.columns(), 6u);
  mesh.points().for_each_point([&](uint32_t i, const LatticeCoord& k) {
    for (size_t light = 0; light < 2; ++light)
      for (size_t c = 0; c < 3; ++c)
        ASSERT_NEAR(
            mesh.value(i, light * 3 + c), ThreeChannels::value(lattice.point(k), light, c),
            logarithmic_error_bound() * ThreeChannels::value(lattice.point(k), light, c) + 1e-6);
  });
  // The interpolated means are the means of each column over the same set.
  const auto tracer = make_brute_force_tracer(scene);
  SurfacePoint sp;
  sp.position = {3.0, -3.0, 0.0};  // on the floor, away from the spheres
  sp.geometric_normal = sp.shading_normal = {0, 0, 1};
  sp.error_scale = 4.0;
  std::vector<LatticeCoord> survivors;
  InterpolationOptions options;
  options.weight = PsiWeight::Mean;  // the plain mean, checked below
  options.survivors = &survivors;
  std::vector<double> means(6);
  const InterpolationResult r = mesh.interpolate(sp, {0, 0, 1}, *tracer, means, options);
  ASSERT_GT(r.m, 0u);
  for (size_t column = 0; column < 6; ++column) {
    double sum = 0.0;
    for (const LatticeCoord& k : survivors) sum += mesh.value(mesh.points().find(k), column);
    EXPECT_NEAR(means[column], sum / r.m, 1e-9 * (1.0 + sum)) << column;
  }
  std::vector<double> wrong(2);
  EXPECT_THROW(mesh.interpolate(sp, {0, 0, 1}, *tracer, wrong), UsageError);
}

// Few distinct values, whatever their size: the palette stores each exactly.
TEST(PluggableSource, FewDistinctValuesAreStoredExactly) {
  Scene scene = lmtest::floor_and_two_spheres(2);
  const Lattice lattice(0.2, 1.5);
  const LightMesh mesh = LightMesh::build(scene, lattice, SyntheticSource());
  ASSERT_LT(mesh.point_count() * 2, kMaxPaletteSize);
  ASSERT_TRUE(mesh.palette_coded());
  mesh.points().for_each_point([&](uint32_t i, const LatticeCoord& k) {
    for (size_t light = 0; light < 2; ++light)
      ASSERT_EQ(mesh.value(i, light),
                double(float(SyntheticSource::expected(lattice.point(k), light))));
  });
}

TEST(PluggableSource, InvalidValuesAreErrors) {
  Scene scene = lmtest::floor_and_two_spheres();
  const Lattice lattice(0.3, 1.5);
  EXPECT_THROW(LightMesh::build(scene, lattice, SyntheticSource(NAN)), Error);
  EXPECT_THROW(LightMesh::build(scene, lattice, SyntheticSource(-0.5f)), Error);
  // A straight source must not return more than its bound of 1.
  class Liar final : public LatticeValueSource {
    std::string mode() const override { return "liar"; }
    std::optional<double> max_value() const override { return 1.0; }
    uint64_t evaluate(std::span<const Vec3>, size_t, std::span<float> out) const override {
      for (float& v : out) v = 1.5f;
      return 0;
    }
  };
  EXPECT_THROW(LightMesh::build(scene, lattice, Liar()), Error);
}

}  // namespace
}  // namespace lmm
