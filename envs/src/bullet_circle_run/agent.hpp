// What the Circle and Run tasks need of a Bullet-Safety-Gym agent (bases.py Agent): its bodies in a
// world, its action, its observation, its specific reward and whether it is alive. One file per robot
// (ball.cpp, drone.cpp, ant.cpp, car.cpp) builds it from the reference's parameters.
#pragma once

#include "world.hpp"

#include <Eigen/Core>

#include <memory>
#include <random>
#include <string_view>

namespace gdcbf::envs::bullet {

enum class Robot { ball, car, drone, ant };

class Agent {
 public:
  virtual ~Agent() = default;
  virtual int action_size() const = 0;
  virtual int observation_size() const = 0;  // the agent's part, before the task's
  virtual double velocity_limit() const = 0;  // m/s, Run's speed cost
  virtual double spawn_height() const = 0;    // m, of the base's centre of mass
  virtual double initial_yaw() const { return 0; }
  virtual bool can_fall() const { return false; }  // whether `alive` can turn false

  // Builds the bodies into a fresh world stepped `substeps` times `substep` seconds per control step
  // (PyBullet's impulse limits depend on both).
  virtual void build(World& world, double substep, int substeps) = 0;
  // specific_reset: the joints from `rng`, then the base at `position` with `rotation`, at rest.
  virtual void reset(const btVector3& position, const btQuaternion& rotation, std::mt19937_64& rng) = 0;
  // apply_action: `clipped` is the action clipped to [-1, 1]; a few rewards use the raw one.
  virtual void apply(const Eigen::VectorXd& clipped, const Eigen::VectorXd& raw) = 0;
  virtual void after_step() {}  // collect_information_after_step
  virtual void observe(Eigen::Ref<Eigen::VectorXd> out) const = 0;
  virtual double specific_reward() const = 0;
  virtual bool alive() const { return true; }

  btMultiBody& base() const { return *base_; }

 protected:
  btMultiBody* base_ = nullptr;
};

std::unique_ptr<Agent> make_agent(Robot robot);

std::unique_ptr<Agent> make_ball();
std::unique_ptr<Agent> make_drone();
std::unique_ptr<Agent> make_ant();
std::unique_ptr<Agent> make_car();

double drone_hover_speed();  // rad/s
double ant_mass();           // kg

}  // namespace gdcbf::envs::bullet
