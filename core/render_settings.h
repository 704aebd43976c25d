#pragma once
// How a scene is to be rendered: the method and its settings, as the scene file's "integrator"
// block gives them (docs/scene-format.md) and command-line flags override them. Plain data, in
// core so that the scene loader validates a flag and a file value by the same code; each method
// (integrators/) reads the part that is its own.

#include <string>
#include <string_view>

#include "core/enum_names.h"

namespace lmm {

enum class RenderMethod { Rrta, Lmm };
inline constexpr EnumNames<RenderMethod, 2> kRenderMethodNames{
    "method", {{{RenderMethod::Rrta, "rrta"}, {RenderMethod::Lmm, "lmm"}}}};

// straight: a shadow ray's visibility is the product of kt along the segment (formula 1);
// refracted: every light path bent by the semitransparent surfaces counts (formulas 3 and 4).
enum class ShadowMode { Straight, Refracted };
inline constexpr EnumNames<ShadowMode, 2> kShadowModeNames{
    "shadow mode", {{{ShadowMode::Straight, "straight"}, {ShadowMode::Refracted, "refracted"}}}};

// Refracted mode's weight of a path: the product of kt (paper), times the focusing gain
// (physical, energy-conserving caustics).
enum class CausticWeight { Paper, Physical };
inline constexpr EnumNames<CausticWeight, 2> kCausticWeightNames{
    "caustic weight", {{{CausticWeight::Paper, "paper"}, {CausticWeight::Physical, "physical"}}}};

// LMM without a cache file: preprocess only the lattice points (and lights) this frame's shaded
// points read, found by a pass of the Whitted tree before the render (view), or every point near
// a surface (all); the image is the same. Auto chooses view when the values it may save outweigh
// the pass.
enum class LatticePoints { Auto, View, All };
inline constexpr EnumNames<LatticePoints, 3> kLatticePointsNames{
    "lattice points",
    {{{LatticePoints::Auto, "auto"}, {LatticePoints::View, "view"}, {LatticePoints::All, "all"}}}};

// Refracted LMM: the refracted part of the lattice values is seen along its mean arrival
// direction (arrival), or along the straight direction to the light as in formula (5) (straight).
enum class LmmDirections { Arrival, Straight };
inline constexpr EnumNames<LmmDirections, 2> kLmmDirectionsNames{
    "LMM directions",
    {{{LmmDirections::Arrival, "arrival"}, {LmmDirections::Straight, "straight"}}}};

// How Psi averages the survivors' values: the paper's plain mean of formula (5) (mean), or a
// mean weighted by a compact kernel of the distance to P that falls smoothly to 0 at the radius
// (smooth, the default), so that a lattice point entering or leaving the sphere changes the
// shade gradually instead of by 1/m: no lit streaks where one lattice point at the sphere's edge
// sees the light (docs/method.md, section 3).
enum class PsiWeight { Mean, Smooth };
inline constexpr EnumNames<PsiWeight, 2> kPsiWeightNames{
    "Psi weight", {{{PsiWeight::Mean, "mean"}, {PsiWeight::Smooth, "smooth"}}}};

inline std::string_view to_string(RenderMethod v) { return kRenderMethodNames.name(v); }
inline std::string_view to_string(ShadowMode v) { return kShadowModeNames.name(v); }
inline std::string_view to_string(CausticWeight v) { return kCausticWeightNames.name(v); }
inline std::string_view to_string(LatticePoints v) { return kLatticePointsNames.name(v); }
inline std::string_view to_string(LmmDirections v) { return kLmmDirectionsNames.name(v); }
inline std::string_view to_string(PsiWeight v) { return kPsiWeightNames.name(v); }

// The smallest interpolation radius factor kl: below sqrt(3)/2 a point at the centre of a lattice
// cell has no lattice point within kl * h.
inline constexpr double kMinRadiusFactor = 0.86602540378443864676;
// The largest: Psi looks at about 4.19 * kl^3 lattice points per shaded point (2145 at 8, 152
// times the default 1.5's), and every lattice point within kl * h of a surface is stored, so a
// radius of 1e6 steps never finishes. Figure 8 of the paper goes up to kl = 4.
inline constexpr double kMaxRadiusFactor = 8.0;

// LMM's own settings (section 3 of the method document): the lattice and its interpolation
// sphere, where its values are kept between runs, which of its points are computed, and how
// refracted values are seen.
// light_mesh.step "auto": h = the scene bounds' diagonal / kAutoStepDivisor, resolved when LMM
// prepares (lightmesh/lattice.h, resolved_step). 200 steps across the diagonal put about 100
// lattice steps across a model standing on its stage's floor (whose shadow region roughly
// doubles the diagonal): a shadow edge then spans a few pixels' worth of lattice at 800 x 600,
// and the lattice near the surfaces stays in the low millions of points for one light.
inline constexpr double kAutoStepDivisor = 200.0;

struct LightMeshSettings {
  double step = 0.15;          // lattice step h (unused when auto_step)
  bool auto_step = false;      // h from the scene's size (kAutoStepDivisor)
  double radius_factor = 1.5;  // kl: interpolation sphere radius r = kl * h
  std::string cache;           // file of the preprocessed light mesh; empty: none
  LatticePoints lattice_points = LatticePoints::Auto;
  LmmDirections directions = LmmDirections::Arrival;
  PsiWeight weight = PsiWeight::Smooth;  // an interpolation choice: not in the cache key
};

// Refracted mode's path search (docs/refracted-paths.md), shared by both methods.
struct RefractedPathSettings {
  int max_crossings = 4;      // refracting surfaces one path may cross, in [1, 64]
  int path_grid = 128;        // emission directions per side of a light's wavefront, [2, 4096]
  bool exact_spheres = true;  // analytic spheres by the exact solver (else by the wavefront)
  // Newton seeds per (point, light, refractor) query, [0, 1e6]; 0: 16 per grid side
  // (LightPathOptions::max_seeds_per_query).
  int max_seeds = 0;
};

// The most shadow rays per shading point a light-sampling render may ask for.
inline constexpr int kMaxLightSamples = 1 << 20;

struct IntegratorSettings {
  RenderMethod method = RenderMethod::Rrta;
  // RRTA only: trace this many shadow rays per shading point, to lights drawn in proportion to
  // their unshadowed contribution Q(i,P) (unbiased: each weighted by 1 / (K p_i)); 0, or at least
  // the number of lights, traces every light (exact RRTA). The many-light baseline.
  int light_samples = 0;
  ShadowMode shadows = ShadowMode::Straight;
  CausticWeight caustic_weight = CausticWeight::Paper;
  RefractedPathSettings paths;
  LightMeshSettings light_mesh;  // read by LMM only
};

}  // namespace lmm
