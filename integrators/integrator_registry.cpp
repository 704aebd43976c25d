#include <map>

#include "core/error.h"
#include "integrators/integrator.h"
#include "integrators/lmm.h"
#include "integrators/rrta.h"

namespace lmm {

namespace {

// The one table of rendering methods. Adding a method is one line here and one file pair.
const std::map<std::string, IntegratorFactory, std::less<>>& registry() {
  static const std::map<std::string, IntegratorFactory, std::less<>> table{
      {"rrta", make_rrta_integrator},
      {"lmm", make_lmm_integrator},
  };
  return table;
}

}  // namespace

ShadowMode parse_shadow_mode(std::string_view text) {
  if (text == "straight") return ShadowMode::Straight;
  if (text == "refracted") return ShadowMode::Refracted;
  throw UsageError("unknown shadow mode '" + std::string(text) +
                   "' (expected 'straight' or 'refracted')");
}

std::string_view to_string(ShadowMode mode) {
  return mode == ShadowMode::Straight ? "straight" : "refracted";
}

std::unique_ptr<Integrator> make_integrator(std::string_view method, const Scene& scene,
                                            const RayTracer& tracer,
                                            const IntegratorSettings& settings) {
  const auto it = registry().find(method);
  if (it == registry().end()) {
    std::string known;
    for (const auto& [name, factory] : registry()) known += (known.empty() ? "" : ", ") + name;
    throw UsageError("unknown method '" + std::string(method) + "' (known: " + known + ")");
  }
  return it->second(scene, tracer, settings);
}

std::vector<std::string> integrator_names() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : registry()) names.push_back(name);
  return names;
}

}  // namespace lmm
