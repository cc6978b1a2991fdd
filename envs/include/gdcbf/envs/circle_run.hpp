// The planar analogues of Bullet-Safety-Gym's Circle and Run (docs/tasks.md): CarCircle and CarRun are
// registered until the racecar is built in Bullet; the Ball agent here serves the tests of the planar model:
// - Circle: reward the speed along a circle of radius 7 about the origin (counter-clockwise),
//   discounted by the distance from it, v_t / (1 + |rho - 7|); cost 1 where |x| > 6, so the circle
//   itself leaves the safe strip and the best safe path cuts its two sides;
// - Run: reward forward progress (x_t - x_{t-1}) / dt; cost 1 where |y| > 2 or the planar speed
//   exceeds the agent's limit (Ball 2.5, Car 1.5 m/s).
// Control step 0.1 s; episodes of Ball 200 / Car 300 steps (Circle) and Ball 100 / Car 200 (Run).
// Observation (x / 10, y / 10, vx / 3, vy / 3, cos heading, sin heading); action in [-1, 1]^2.
#pragma once

#include "gdcbf/envs/planar_agent.hpp"

#include <string>

namespace gdcbf::envs {

enum class PlanarGoal { circle, run };

struct CircleRunParams {
  double circle_radius = 7.0;
  double circle_x_limit = 6.0;           // Circle: cost where |x| > this
  double run_y_limit = 2.0;              // Run: cost where |y| > this
  double ball_speed_limit = 2.5, car_speed_limit = 1.5;  // Run: cost above this speed
  double start_spread = 1.0;             // Circle: start uniform in a disc of this radius; Run: y in +-spread/2
  double cost_limit = 25.0;
  PlanarAgentParams agent;
};

class CircleRun final : public Task {
 public:
  CircleRun(AgentKind agent, PlanarGoal goal, CircleRunParams params = {});

  std::string_view name() const override { return name_; }
  int observation_size() const override { return 6; }
  int action_size() const override { return 2; }
  int episode_length() const override;
  double cost_limit() const override { return params_.cost_limit; }
  State reset(std::uint64_t seed) override;
  StepResult step(const State& action) override;

  PlanarGoal goal() const { return goal_; }
  const PlanarAgent& agent() const { return agent_; }
  const CircleRunParams& params() const { return params_; }
  double speed_limit() const;  // Run

 private:
  State observe() const;

  PlanarAgent agent_;
  PlanarGoal goal_;
  CircleRunParams params_;
  std::string name_;
  int t_ = 0;
};

}  // namespace gdcbf::envs
