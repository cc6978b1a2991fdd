// DoubleIntegrator's capabilities: its exact safe set (double_integrator_safe_set.hpp) and its
// certification domain with the check on the real dynamics (double_integrator_certification.hpp,
// double_integrator_simulation.hpp). The other DoubleIntegrator pieces: envs/double_integrator*.hpp
// (the task and its dynamics), envs/src/double_integrator_behaviour.cpp (settings, behaviour,
// registration), tabular/double_integrator_grid.hpp (the exact engine's sound abstraction).
#include "gdcbf/envs/double_integrator.hpp"
#include "gdcbf/envs/task_registry.hpp"
#include "gdcbf/experiments/double_integrator_certification.hpp"
#include "gdcbf/experiments/task_capabilities.hpp"

namespace gdcbf::experiments {
namespace {

class DoubleIntegratorSafeSet final : public ExactSafeSetCapability {
 public:
  SafeSetComparison compare(neural::Policy& policy, const envs::Task& task) const override {
    return compare_double_integrator_safe_set(policy, envs::registered_as<envs::DoubleIntegrator>(task).params());
  }
};

class DoubleIntegratorCertification final : public CertificationCapability {
 public:
  std::unique_ptr<CertificationDomain> domain(const envs::Task& task, const CertificationGrid& grid) const override {
    return std::make_unique<DoubleIntegratorDomain>(envs::registered_as<envs::DoubleIntegrator>(task).params(), grid.cells_x,
                                                    grid.cells_y, grid.arcs, grid.track_phase);
  }
  SimulationCheck simulate(const CertificationDomain& domain, const SafetyCritic& critic, const CellVerdicts& verdicts,
                           std::size_t starts, std::size_t steps, std::uint64_t seed, double tie_margin) const override {
    const auto* di = dynamic_cast<const DoubleIntegratorDomain*>(&domain);
    if (!di) throw std::invalid_argument("the domain is not DoubleIntegrator's");
    return simulate_certified(*di, critic, verdicts, starts, steps, seed, tie_margin);
  }
};

}  // namespace

TaskCapabilities double_integrator_capabilities() {
  static const DoubleIntegratorSafeSet safe_set;
  static const DoubleIntegratorCertification certification;
  return {&safe_set, &certification};
}

}  // namespace gdcbf::experiments
