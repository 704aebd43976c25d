#include "apps/cli_options.h"

#include <cstdio>

#include "core/error.h"

namespace lmm {

std::string resolution_override(const std::string& resolution) {
  int w = 0, h = 0;
  char extra = 0;
  if (std::sscanf(resolution.c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w <= 0 || h <= 0)
    throw UsageError("--res expects WIDTHxHEIGHT with positive integers, e.g. 1280x720; got '" +
                     resolution + "'");
  return "camera.resolution=[" + std::to_string(w) + "," + std::to_string(h) + "]";
}

}  // namespace lmm
