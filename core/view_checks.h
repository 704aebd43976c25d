#pragma once
// Checks of what a camera will see that deserve a warning before a long render, and of what it
// saw after: a shape seen exactly edge-on (a flat model whose plane holds the eye renders as
// nothing) and an image that came out all black.

#include <string>
#include <vector>

#include "core/image.h"
#include "core/scene.h"

namespace lmm {

// Below this fraction of its face-on area a shape counts as seen edge-on.
inline constexpr double kEdgeOnAreaFraction = 0.01;

// The names of the meshes and instances in front of the camera whose projected area is below
// kEdgeOnAreaFraction of the area their triangles would cover facing the camera at the same
// distances. Large shapes are judged on an even sample of about 4096 of their triangles.
std::vector<std::string> edge_on_shapes(const Scene& scene);

// True when every pixel of the beauty image is exactly 0 in every channel.
bool is_black(const Image& image);

}  // namespace lmm
