#include <stdexcept>

#include "integrators/abm_pece.h"
#include "integrators/hht.h"
#include "integrators/rk45.h"

namespace flexmbd {

const char* integratorNames() { return "abm-pece, rk45, hht, generalized-alpha"; }

std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const IntegratorOptions& o) {
  if (name == "abm-pece") return std::make_unique<AbmPece>(o);
  if (name == "rk45") return std::make_unique<Rk45>(o);
  if (name == "hht") return std::make_unique<Hht>(o);
  if (name == "generalized-alpha") return std::make_unique<Hht>(o, Hht::Scheme::GeneralizedAlpha);
  throw std::invalid_argument("integrator '" + name + "' is not available (available: " +
                              std::string(integratorNames()) + ")");
}

}  // namespace flexmbd
