#pragma once
// lmm render --pixel x,y: one pixel rendered with a trace observer, its Whitted tree printed.

#include "core/scene.h"
#include "integrators/render_job.h"

namespace lmm {

// Renders pixel (x, y) of `scene` as `job` says (its window already set to that pixel) and
// prints the pixel's value and its Whitted tree to stdout: each hit's depth, kind of ray, point,
// normal and material, and per light Q, the shadow's visibility (straight or refracted) and,
// with LMM, the interpolated value.
void print_pixel_trace(const Scene& scene, RenderJobOptions job, int x, int y);

}  // namespace lmm
