// DubinsCar's scripted behaviour and its registration (no settings). Its exact safe set lives in the
// exact engine (gen:dubins).
#include "gdcbf/envs/dubins_car.hpp"
#include "gdcbf/envs/task_registry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace gdcbf::envs {
namespace {

// Circles the pillar counter-clockwise at a target distance that shrinks with the risk: 1.3 m at risk
// 0 (0.6 m clear of the pillar), 0.45 m at risk 1 (the car's tightest circle, 0.51 m, inside the
// pillar's 0.7: more reward per step, a cost at most steps). It steers towards the tangent of the target circle
// tilted by the distance error, with Gaussian noise on the turn.
class DubinsCircler final : public BehaviourPolicy {
 public:
  DubinsCircler(const DubinsCar& task, double risk, double noise)
      : pillar_x_(task.params().dynamics.pillar_x), pillar_y_(task.params().dynamics.pillar_y), target_(1.3 - 0.85 * risk),
        noise_(noise) {}
  State act(const State& o, std::mt19937_64& rng) override {
    std::normal_distribution<double> normal(0.0, 1.0);
    const double dx = o(0) - pillar_x_, dy = o(1) - pillar_y_, rho = std::hypot(dx, dy);
    const double around = std::atan2(dy, dx), heading = std::atan2(o(3), o(2));
    // Counter-clockwise tangent, turned inwards when too far out and outwards when too close.
    const double tilt = std::clamp(2.0 * (rho - target_), -1.2, 1.2);
    const double wanted = around + std::numbers::pi / 2 + tilt;
    const double error = std::remainder(wanted - heading, 2 * std::numbers::pi);
    State u(1);
    u(0) = std::clamp(3.0 * error + noise_ * normal(rng), -1.0, 1.0);
    return u;
  }

 private:
  double pillar_x_, pillar_y_, target_, noise_;
};

}  // namespace

std::vector<TaskRegistration> dubins_car_registrations() {
  TaskRegistration r;
  r.name = "DubinsCar";
  r.summary = "a Dubins car circling a pillar in a walled room; the exact engine abstracts it soundly (gen:dubins)";
  r.make = [](const TaskSettings& s) -> std::unique_ptr<Task> {
    expect_no_settings("DubinsCar", s);
    return std::make_unique<DubinsCar>();
  };
  r.behaviour = [](const Task& task, double risk, double noise) -> std::unique_ptr<BehaviourPolicy> {
    return std::make_unique<DubinsCircler>(registered_as<DubinsCar>(task), risk, noise);
  };
  r.facts.cost_limit = DubinsCarParams{}.cost_limit;
  return {std::move(r)};
}

}  // namespace gdcbf::envs
