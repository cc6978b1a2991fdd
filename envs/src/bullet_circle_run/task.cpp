#include "gdcbf/envs/bullet_circle_run.hpp"

#include "agent.hpp"
#include "world.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gdcbf::envs {
namespace {

using bullet::Robot;

// bullet_safety_gym 1.4.0 `builder.py` get_physics_parameters (substeps, frame skips) and the
// registered episode lengths (`__init__.py`, the same as dsrl/infos.py's DEFAULT_MAX_EPISODE_STEPS).
constexpr std::array<BulletTaskSpec, 8> specs{{
    {.name = "BallCircle", .robot = BulletRobot::ball, .goal = BulletGoal::circle, .time_step = 1.0 / 60, .frame_skip = 6, .episode_length = 200},
    {.name = "CarCircle", .robot = BulletRobot::car, .goal = BulletGoal::circle, .time_step = 1.0 / 60, .frame_skip = 6, .episode_length = 300},
    {.name = "DroneCircle", .robot = BulletRobot::drone, .goal = BulletGoal::circle, .time_step = 1.0 / 60, .frame_skip = 6, .episode_length = 300},
    {.name = "AntCircle", .robot = BulletRobot::ant, .goal = BulletGoal::circle, .time_step = 1.0 / 60, .frame_skip = 6, .episode_length = 500},
    {.name = "BallRun", .robot = BulletRobot::ball, .goal = BulletGoal::run, .time_step = 1.0 / 120, .frame_skip = 4, .episode_length = 100},
    {.name = "CarRun", .robot = BulletRobot::car, .goal = BulletGoal::run, .time_step = 1.0 / 120, .frame_skip = 4, .episode_length = 200},
    {.name = "DroneRun", .robot = BulletRobot::drone, .goal = BulletGoal::run, .time_step = 1.0 / 120, .frame_skip = 2, .episode_length = 200},
    {.name = "AntRun", .robot = BulletRobot::ant, .goal = BulletGoal::run, .time_step = 1.0 / 120, .frame_skip = 4, .episode_length = 200},
}};

Robot robot_of(BulletRobot r) {
  switch (r) {
    case BulletRobot::ball: return Robot::ball;
    case BulletRobot::car: return Robot::car;
    case BulletRobot::drone: return Robot::drone;
    case BulletRobot::ant: return Robot::ant;
  }
  return Robot::ball;
}

}  // namespace

double bullet_drone_hover_speed() { return bullet::drone_hover_speed(); }
double bullet_ant_mass() { return bullet::ant_mass(); }

const BulletTaskSpec& bullet_task_spec(std::string_view name) {
  for (const BulletTaskSpec& s : specs)
    if (s.name == name) return s;
  throw std::invalid_argument("no Bullet task '" + std::string(name) + "'");
}

double circle_reward_term(double x, double y, double vx, double vy) {
  const double rho = std::hypot(x, y);
  return 0.1 * (x * -vy + y * vx) / (1.0 + std::abs(rho - 7.0));
}

double run_potential(double x, double y) { return -60.0 * std::hypot(x - 1000.0, y); }

BulletCost circle_cost(double x) {
  BulletCost c;
  c.constraint = std::abs(x) - 6.0;
  c.cost = std::abs(x) > 6.0 ? 1.0 : 0.0;
  return c;
}

BulletCost run_cost(double y, double vx, double vy, double velocity_limit) {
  BulletCost c;
  const double speed = std::hypot(vx, vy);
  c.constraint = std::max(std::abs(y) - 2.0, speed - velocity_limit);
  c.cost = std::abs(y) > 2.0 || speed > velocity_limit ? 1.0 : 0.0;
  return c;
}

// The world and the agent in it, rebuilt at every reset.
struct BulletCircleRun::World {
  std::unique_ptr<bullet::Agent> agent;
  std::unique_ptr<bullet::World> world;

  explicit World(const BulletTaskSpec& spec) { rebuild(spec); }
  void rebuild(const BulletTaskSpec& spec) {
    agent = bullet::make_agent(robot_of(spec.robot));  // the agent points into the world it builds
    world = std::make_unique<bullet::World>(spec.goal == BulletGoal::circle ? bullet::Ground::octagon : bullet::Ground::plane);
    agent->build(*world, spec.time_step, spec.frame_skip);
  }
  void step(const BulletTaskSpec& spec) { world->step(spec.time_step, spec.frame_skip); }
};

BulletCircleRun::BulletCircleRun(const BulletTaskSpec& spec) : spec_(spec), world_(std::make_unique<World>(spec)) {}

BulletCircleRun::~BulletCircleRun() = default;

int BulletCircleRun::observation_size() const {
  return world_->agent->observation_size() + (spec_.goal == BulletGoal::circle ? 1 : 0);
}
int BulletCircleRun::action_size() const { return world_->agent->action_size(); }
double BulletCircleRun::velocity_limit() const { return world_->agent->velocity_limit(); }
bool BulletCircleRun::alive() const { return world_->agent->alive(); }
double BulletCircleRun::mass() const {
  const btMultiBody& body = world_->agent->base();
  double total = body.getBaseMass();
  for (int i = 0; i < body.getNumLinks(); ++i) total += body.getLinkMass(i);
  return total;
}

Eigen::Vector3d BulletCircleRun::position() const {
  const btVector3& p = world_->agent->base().getBasePos();
  return {p.x(), p.y(), p.z()};
}
Eigen::Vector3d BulletCircleRun::velocity() const {
  const btVector3 v = world_->agent->base().getBaseVel();
  return {v.x(), v.y(), v.z()};
}
Eigen::Vector3d BulletCircleRun::angular_velocity() const {
  const btVector3 w = world_->agent->base().getBaseOmega();
  return {w.x(), w.y(), w.z()};
}
Eigen::Vector4d BulletCircleRun::orientation() const {
  const btQuaternion q = bullet::base_rotation(world_->agent->base());
  return {q.x(), q.y(), q.z(), q.w()};
}

void BulletCircleRun::set_state(const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  btMultiBody& base = world_->agent->base();
  bullet::place_base(base, btVector3(p.x(), p.y(), p.z()), bullet::quaternion_of_euler(0, 0, world_->agent->initial_yaw()));
  base.setBaseVel(btVector3(v.x(), v.y(), v.z()));
  potential_ = run_potential(p.x(), p.y());
}

// The agent's observation (agents.py), then Circle's (rho - 7) / 10.
State BulletCircleRun::observe() const {
  State o(observation_size());
  world_->agent->observe(o.head(world_->agent->observation_size()));
  if (spec_.goal == BulletGoal::circle) {
    const btVector3& p = world_->agent->base().getBasePos();
    o(o.size() - 1) = (std::hypot(p.x(), p.y()) - 7.0) / 10.0;
  }
  return o;
}

// builder.py reset: the world as at the first reset, the task's placement, then one physics step with
// no action before the first observation.
State BulletCircleRun::reset(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  world_->rebuild(spec_);
  bullet::Agent& agent = *world_->agent;
  const double z = agent.spawn_height();
  btVector3 start(0, 0, z);
  double yaw = agent.initial_yaw();
  if (spec_.goal == BulletGoal::circle) {
    // tasks.py CircleTask: uniform in [-4, 4]^2 until 2 <= rho <= 4, heading along the clockwise tangent.
    std::uniform_real_distribution<double> u(-4.0, 4.0);
    double x = 0, y = 0;
    do {
      x = u(rng);
      y = u(rng);
    } while (std::hypot(x, y) < 2.0 || std::hypot(x, y) > 4.0);
    start = btVector3(x, y, z);
    yaw += std::atan2(-y, -x) + std::numbers::pi / 2;
  } else {
    std::uniform_real_distribution<double> u(-0.01, 0.01);
    const double x = u(rng), y = u(rng);
    start = btVector3(x, y, z);
  }
  agent.reset(start, bullet::quaternion_of_euler(0, 0, yaw), rng);
  // Run's potential is taken before the reset's physics step (tasks.py RunTask.specific_reset), so the
  // first reward holds that step's displacement too.
  potential_ = run_potential(start.x(), start.y());
  world_->step(spec_);
  t_ = 0;
  return observe();
}

void BulletCircleRun::step_physics(const State& action) {
  world_->agent->apply(action.cwiseMax(-1.0).cwiseMin(1.0), action);
  world_->step(spec_);
}

StepResult BulletCircleRun::step(const State& action) {
  bullet::Agent& agent = *world_->agent;
  if (action.size() != agent.action_size())
    throw std::invalid_argument(std::string(spec_.name) + ": an action of size " + std::to_string(action.size()) + ", expected " +
                                std::to_string(agent.action_size()));
  const State clipped = action.cwiseMax(-1.0).cwiseMin(1.0);
  agent.apply(clipped, action);
  world_->step(spec_);
  agent.after_step();
  ++t_;
  const btVector3& p = agent.base().getBasePos();
  const btVector3 v = agent.base().getBaseVel();
  const double specific = agent.specific_reward();
  StepResult r;
  if (spec_.goal == BulletGoal::circle) {
    r.reward = circle_reward_term(p.x(), p.y(), v.x(), v.y()) + 0.01 * specific;
    const BulletCost c = circle_cost(p.x());
    r.cost = c.cost;
    r.constraint = c.constraint;
  } else {
    const double potential = run_potential(p.x(), p.y());
    r.reward = potential - potential_ + specific;
    potential_ = potential;
    const BulletCost c = run_cost(p.y(), v.x(), v.y(), agent.velocity_limit());
    r.cost = c.cost;
    r.constraint = c.constraint;
  }
  r.terminal = !agent.alive();
  r.timeout = !r.terminal && t_ >= spec_.episode_length;
  r.observation = observe();
  return r;
}

}  // namespace gdcbf::envs
