#pragma once
// A rectangle or disc of point lights sharing one total intensity: an area light as the point
// lights this renderer (and the paper's many-light scenes, 4 x 4 patches) work with. Expanded
// at load time, so every method sees plain point lights.

#include <cstdint>
#include <vector>

#include "core/colour.h"
#include "core/math.h"
#include "core/scene.h"

namespace lmm {

struct LightArray {
  enum class Shape { Rectangle, Disc };
  Shape shape = Shape::Rectangle;
  Vec3 centre;
  // Rectangle: its two full edge vectors (lights on a count[0] x count[1] grid of cell centres).
  // Disc: two orthogonal radius vectors spanning it (count[0] rings of equal area, count[1]
  // lights on each, every other ring turned by half a step).
  Vec3 u, v;
  int count[2] = {1, 1};
  Rgb total_intensity{1.0};  // split evenly over the count[0] * count[1] lights
  Falloff falloff = Falloff::InverseSquare;
  // Each light moves within its cell by up to jitter (0..1) of the cell, from `seed`: the same
  // seed, the same lights, on any machine.
  double jitter = 0.0;
  uint64_t seed = 0;
};

// The most lights one array expands to (a typo in count must not make a million lights).
inline constexpr int kMaxLightArrayLights = 65536;

// The array's point lights, in grid order (count[0] outer). The caller validates the array.
std::vector<PointLight> expand_light_array(const LightArray& array);

}  // namespace lmm
