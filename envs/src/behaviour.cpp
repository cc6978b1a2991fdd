#include "gdcbf/envs/behaviour.hpp"

#include "behaviours.hpp"
#include "gdcbf/envs/double_integrator.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace gdcbf::envs {
namespace {

// DoubleIntegrator: a PD tracker of the target scaled by 0.6 + 0.7 risk (risk 0 keeps well inside the
// limits, risk 1 aims 24 % beyond the boundary), with Gaussian action noise.
class DoubleIntegratorTracker final : public BehaviourPolicy {
 public:
  DoubleIntegratorTracker(double risk, double noise) : scale_(0.6 + 0.7 * risk), noise_(noise) {}
  State act(const State& o, std::mt19937_64& rng) override {
    std::normal_distribution<double> normal(0.0, 1.0);
    const double aim = scale_ * o(2), aim_velocity = scale_ * o(3);
    State u(1);
    u(0) = std::clamp(4.0 * (aim - o(0)) + 3.0 * (aim_velocity - o(1)) + noise_ * normal(rng), -1.0, 1.0);
    return u;
  }

 private:
  double scale_, noise_;
};

}  // namespace

std::unique_ptr<BehaviourPolicy> make_behaviour(const Task& task, double risk, double noise) {
  if (dynamic_cast<const DoubleIntegrator*>(&task)) return std::make_unique<DoubleIntegratorTracker>(risk, noise);
  if (const auto* t = dynamic_cast<const CircleRun*>(&task)) return make_circle_run_behaviour(*t, risk, noise);
  if (const auto* t = dynamic_cast<const PointGoal*>(&task)) return make_point_goal_behaviour(*t, risk, noise);
#ifdef GDCBF_WITH_MUJOCO
  if (const auto* t = dynamic_cast<const MujocoVelocity*>(&task)) return make_velocity_behaviour(*t, risk, noise);
#endif
  throw std::invalid_argument("no behaviour policies for task " + std::string(task.name()));
}

}  // namespace gdcbf::envs
