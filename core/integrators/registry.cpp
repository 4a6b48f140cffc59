#include <stdexcept>
#include <string>

#include "integrators/abm_pece.h"
#include "integrators/hht.h"
#include "integrators/rk45.h"

namespace flexmbd {

namespace {

// The one list of integrators: traits and a factory each (the order the format lists them).
struct Entry {
  const IntegratorTraits* traits;
  std::unique_ptr<Integrator> (*make)(const IntegratorOptions&);
};

const Entry kIntegrators[] = {
    {&AbmPece::kTraits, [](const IntegratorOptions& o) -> std::unique_ptr<Integrator> {
       return std::make_unique<AbmPece>(o);
     }},
    {&Hht::kHhtTraits, [](const IntegratorOptions& o) -> std::unique_ptr<Integrator> {
       return std::make_unique<Hht>(o, Hht::Scheme::Hht);
     }},
    {&Rk45::kTraits, [](const IntegratorOptions& o) -> std::unique_ptr<Integrator> {
       return std::make_unique<Rk45>(o);
     }},
    {&Hht::kGeneralizedAlphaTraits, [](const IntegratorOptions& o) -> std::unique_ptr<Integrator> {
       return std::make_unique<Hht>(o, Hht::Scheme::GeneralizedAlpha);
     }},
};

}  // namespace

const char* integratorNames() {
  static const std::string names = [] {
    std::string s;
    for (const Entry& e : kIntegrators) s += (s.empty() ? "" : ", ") + std::string(e.traits->name);
    return s;
  }();
  return names.c_str();
}

const std::vector<std::string>& registeredIntegrators() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const Entry& e : kIntegrators) v.emplace_back(e.traits->name);
    return v;
  }();
  return names;
}

const IntegratorTraits* integratorTraits(const std::string& name) {
  for (const Entry& e : kIntegrators)
    if (name == e.traits->name) return e.traits;
  return nullptr;
}

std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const IntegratorOptions& o) {
  for (const Entry& e : kIntegrators)
    if (name == e.traits->name) return e.make(o);
  throw std::invalid_argument("integrator '" + name + "' is not available (available: " +
                              std::string(integratorNames()) + ")");
}

}  // namespace flexmbd
