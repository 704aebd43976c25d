#include <map>

#include "core/error.h"
#include "integrators/integrator.h"
#include "integrators/lmm.h"
#include "integrators/rrta.h"

namespace lmm {

namespace {

// The one table of rendering methods. Adding a method is a name in core's kRenderMethodNames,
// one line here and one file pair.
const std::map<RenderMethod, IntegratorFactory>& registry() {
  static const std::map<RenderMethod, IntegratorFactory> table{
      {RenderMethod::Rrta, make_rrta_integrator},
      {RenderMethod::Lmm, make_lmm_integrator},
  };
  return table;
}

}  // namespace

std::unique_ptr<Integrator> make_integrator(const Scene& scene, const RayTracer& tracer,
                                            const IntegratorSettings& settings,
                                            const IntegratorContext& context) {
  const auto it = registry().find(settings.method);
  if (it == registry().end())
    throw Error("internal: no integrator for method '" + std::string(to_string(settings.method)) +
                "'");
  return it->second(scene, tracer, settings, context);
}

}  // namespace lmm
