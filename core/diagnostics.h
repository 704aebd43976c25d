#pragma once
// Libraries do not print: what deserves a look but is no error (a cache that was stale, a mesh
// that refracts facet by facet) goes to a sink the app passes down, as the scene loader's
// warning handler does for located input.

#include <functional>
#include <string>

namespace lmm {

using WarningSink = std::function<void(const std::string& message)>;

inline void warn(const WarningSink& sink, const std::string& message) {
  if (sink) sink(message);
}

}  // namespace lmm
