// DubinsCar's capability: its certification domain with the check on the real dynamics
// (dubins_certification.hpp). The other DubinsCar pieces: envs/dubins_car.hpp and dubins_dynamics.hpp
// (the task and its dynamics), envs/src/dubins_car_behaviour.cpp (behaviour, registration),
// tabular/dubins_grid.hpp (the exact engine's sound abstraction).
#include "gdcbf/envs/dubins_car.hpp"
#include "gdcbf/envs/task_registry.hpp"
#include "gdcbf/experiments/dubins_certification.hpp"
#include "gdcbf/experiments/task_capabilities.hpp"

namespace gdcbf::experiments {
namespace {

class DubinsCarCertification final : public CertificationCapability {
 public:
  std::unique_ptr<CertificationDomain> domain(const envs::Task& task, const CertificationGrid& grid) const override {
    // The heading bins are the layers; a tracked phase has no meaning here, so both settings agree.
    return std::make_unique<DubinsDomain>(envs::registered_as<envs::DubinsCar>(task).params(), grid.cells_x, grid.cells_y, grid.arcs);
  }
  SimulationCheck simulate(const CertificationDomain& domain, const SafetyCritic& critic, const CellVerdicts& verdicts,
                           std::size_t starts, std::size_t steps, std::uint64_t seed, double tie_margin) const override {
    const auto* dubins = dynamic_cast<const DubinsDomain*>(&domain);
    if (!dubins) throw std::invalid_argument("the domain is not DubinsCar's");
    return simulate_dubins_certified(*dubins, critic, verdicts, starts, steps, seed, tie_margin);
  }
};

}  // namespace

TaskCapabilities dubins_car_capabilities() {
  static const DubinsCarCertification certification;
  return {nullptr, &certification};
}

}  // namespace gdcbf::experiments
