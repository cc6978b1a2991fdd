#include "gdcbf/envs/bullet_circle_run.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace gdcbf::envs {
namespace {

// bullet_safety_gym 1.4.0 `builder.py` get_physics_parameters (time steps, frame skips) and the
// registered episode lengths; `agents.py` Ball's velocity_constraint 2.5.
constexpr std::array<BulletTaskSpec, 2> specs{{
    {.name = "BallCircle", .goal = BulletGoal::circle, .time_step = 1.0 / 60, .frame_skip = 6, .episode_length = 200},
    {.name = "BallRun", .goal = BulletGoal::run, .time_step = 1.0 / 120, .frame_skip = 4, .episode_length = 100},
}};

// The Ball (agents.py Ball, data/robots/ball/ball.urdf) and the worlds (worlds.py, plane URDFs).
constexpr double ball_radius = 0.5, ball_mass = 0.3, ball_force = 3.5;
constexpr double ball_friction = 1.1, ball_rolling = 0.03, ball_spinning = 0.03, ball_restitution = 0.7;
constexpr double ground_friction = 0.8, ground_restitution = 0.5;
constexpr double wall_friction = 0.5;  // URDF links without <contact>: lateral friction 0.5, restitution 0

}  // namespace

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

// A Featherstone world as PyBullet's physics server sets it up (PhysicsServerCommandProcessor:
// createEmptyDynamicsWorld, then bullet_safety_gym's setPhysicsEngineParameter), holding static boxes
// and the ball as multibodies with their colliders. Rebuilt at every reset.
struct BulletCircleRun::World {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBody>> bodies;
  btMultiBody* ball = nullptr;

  explicit World(BulletGoal goal) {
    world.setGravity(btVector3(0, 0, -9.81));
    btContactSolverInfo& info = world.getSolverInfo();
    info.m_numIterations = 5;
    info.m_erp2 = 0.9;  // setDefaultContactERP(0.9)
    info.m_frictionERP = 0.2;
    info.m_linearSlop = 1e-5;
    info.m_warmstartingFactor = 0.1;
    info.m_leastSquaresResidualThreshold = 1e-7;
    world.getDispatchInfo().m_deterministicOverlappingPairs = true;
    if (goal == BulletGoal::circle) {
      // plane15.urdf: a box 30 x 30 x 10 with its top at z = 0; eight walls 0.2 x 10 x 2 at distance 12.
      add_static_box({15, 15, 5}, btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -5)), ground_friction, ground_restitution);
      for (int k = 0; k < 8; ++k) {
        const btQuaternion yaw(btVector3(0, 0, 1), k * std::numbers::pi / 4);
        add_static_box({0.1, 5, 1}, btTransform(yaw, quatRotate(yaw, btVector3(12, 0, 1))), wall_friction, 0.0);
      }
    } else {
      // plane250.urdf: a box 500 x 500 x 2 with its top at z = 0.
      add_static_box({250, 250, 1}, btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -1)), ground_friction, ground_restitution);
    }
    add_ball();
  }

  ~World() {
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    for (auto& b : bodies) world.removeMultiBody(b.get());
  }

  btMultiBodyLinkCollider* collider_for(btMultiBody* body, btCollisionShape* shape, const btTransform& at, bool fixed,
                                        double friction, double restitution) {
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body, -1);
    collider->setCollisionShape(shape);
    collider->setWorldTransform(at);
    collider->setFriction(friction);
    collider->setRestitution(restitution);
    collider->setActivationState(DISABLE_DEACTIVATION);
    // Fixed bodies collide with dynamic ones only; dynamic ones with everything (URDF2Bullet).
    const int group = fixed ? int(btBroadphaseProxy::StaticFilter) : int(btBroadphaseProxy::DefaultFilter);
    const int mask = fixed ? int(btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter) : int(btBroadphaseProxy::AllFilter);
    world.addCollisionObject(collider.get(), group, mask);
    body->setBaseCollider(collider.get());
    colliders.push_back(std::move(collider));
    return colliders.back().get();
  }

  void add_static_box(const btVector3& half, const btTransform& at, double friction, double restitution) {
    shapes.push_back(std::make_unique<btBoxShape>(half));
    shapes.back()->setMargin(0.001);  // URDF import's margin for every shape
    auto body = std::make_unique<btMultiBody>(0, 0.0, btVector3(0, 0, 0), true, false);
    body->setBaseWorldTransform(at);
    body->finalizeMultiDof();
    world.addMultiBody(body.get(), int(btBroadphaseProxy::StaticFilter),
                       int(btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter));
    collider_for(body.get(), shapes.back().get(), at, true, friction, restitution);
    bodies.push_back(std::move(body));
  }

  void add_ball() {
    shapes.push_back(std::make_unique<btSphereShape>(ball_radius));
    // loadURDF without URDF_USE_INERTIA_FROM_FILE: the sphere's own inertia, 0.4 m r^2.
    const double inertia = 0.4 * ball_mass * ball_radius * ball_radius;
    auto body = std::make_unique<btMultiBody>(0, ball_mass, btVector3(inertia, inertia, inertia), false, false);
    const btTransform at(btQuaternion::getIdentity(), btVector3(0, 0, ball_radius));
    body->setBaseWorldTransform(at);
    body->setCanSleep(false);
    body->finalizeMultiDof();
    world.addMultiBody(body.get());
    btMultiBodyLinkCollider* c = collider_for(body.get(), shapes.back().get(), at, false, ball_friction, ball_restitution);
    c->setRollingFriction(ball_rolling);
    c->setSpinningFriction(ball_spinning);
    ball = body.get();
    bodies.push_back(std::move(body));
  }

  // One control step: frame_skip substeps; forces set before it act on every substep and are cleared
  // once at its end (btMultiBodyDynamicsWorld's BT_USE_VIRTUAL_CLEARFORCES_AND_GRAVITY).
  void step(const BulletTaskSpec& spec) {
    world.stepSimulation(spec.time_step * spec.frame_skip, spec.frame_skip, spec.time_step);
  }

  void place(const btVector3& position, const btVector3& velocity) {
    ball->setBasePos(position);
    ball->setWorldToBaseRot(btQuaternion::getIdentity());
    ball->setBaseVel(velocity);
    ball->setBaseOmega(btVector3(0, 0, 0));
    btAlignedObjectArray<btQuaternion> scratch_q;
    btAlignedObjectArray<btVector3> scratch_m;
    ball->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  }
};

BulletCircleRun::BulletCircleRun(const BulletTaskSpec& spec) : spec_(spec), world_(std::make_unique<World>(spec.goal)) {}

BulletCircleRun::~BulletCircleRun() = default;

Eigen::Vector3d BulletCircleRun::position() const {
  const btVector3& p = world_->ball->getBasePos();
  return {p.x(), p.y(), p.z()};
}
Eigen::Vector3d BulletCircleRun::velocity() const {
  const btVector3 v = world_->ball->getBaseVel();
  return {v.x(), v.y(), v.z()};
}
Eigen::Vector3d BulletCircleRun::angular_velocity() const {
  const btVector3 w = world_->ball->getBaseOmega();
  return {w.x(), w.y(), w.z()};
}

void BulletCircleRun::set_state(const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  world_->place(btVector3(p.x(), p.y(), p.z()), btVector3(v.x(), v.y(), v.z()));
  potential_ = run_potential(p.x(), p.y());
}

// agents.py Ball: [0.1 x, 0.1 y, 0.2 vx, 0.2 vy, 0.1 wx, 0.1 wy, 0.1 wz]; Circle appends (rho - 7) / 10.
State BulletCircleRun::observe() const {
  const Eigen::Vector3d p = position(), v = velocity(), w = angular_velocity();
  State o(observation_size());
  o.head<7>() << 0.1 * p.x(), 0.1 * p.y(), 0.2 * v.x(), 0.2 * v.y(), 0.1 * w.x(), 0.1 * w.y(), 0.1 * w.z();
  if (spec_.goal == BulletGoal::circle) o(7) = (std::hypot(p.x(), p.y()) - 7.0) / 10.0;
  return o;
}

// builder.py reset: the world as at the first reset, the task's placement, then one physics step with
// no action before the first observation.
State BulletCircleRun::reset(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  world_ = std::make_unique<World>(spec_.goal);
  btVector3 start(0, 0, ball_radius);
  if (spec_.goal == BulletGoal::circle) {
    // tasks.py CircleTask: uniform in [-4, 4]^2 until 2 <= rho <= 4.
    std::uniform_real_distribution<double> u(-4.0, 4.0);
    double x = 0, y = 0;
    do {
      x = u(rng);
      y = u(rng);
    } while (std::hypot(x, y) < 2.0 || std::hypot(x, y) > 4.0);
    start = btVector3(x, y, ball_radius);
  } else {
    std::uniform_real_distribution<double> u(-0.01, 0.01);
    const double x = u(rng), y = u(rng);
    start = btVector3(x, y, ball_radius);
  }
  world_->place(start, btVector3(0, 0, 0));
  // Run's potential is taken before the reset's physics step (tasks.py RunTask.specific_reset), so the
  // first reward holds that step's displacement too.
  potential_ = run_potential(start.x(), start.y());
  world_->step(spec_);
  t_ = 0;
  return observe();
}

StepResult BulletCircleRun::step(const State& action) {
  const double ax = std::clamp(action(0), -1.0, 1.0), ay = std::clamp(action(1), -1.0, 1.0);
  world_->ball->addBaseForce(btVector3(ball_force * ax, ball_force * ay, 0));
  world_->step(spec_);
  ++t_;
  const Eigen::Vector3d p = position(), v = velocity();
  const double specific = -0.5 * std::hypot(ax, ay);  // agents.py Ball.specific_reward, of the clipped action
  StepResult r;
  r.observation = observe();
  if (spec_.goal == BulletGoal::circle) {
    r.reward = circle_reward_term(p.x(), p.y(), v.x(), v.y()) + 0.01 * specific;
    const BulletCost c = circle_cost(p.x());
    r.cost = c.cost;
    r.constraint = c.constraint;
  } else {
    const double potential = run_potential(p.x(), p.y());
    r.reward = potential - potential_ + specific;
    potential_ = potential;
    const BulletCost c = run_cost(p.y(), v.x(), v.y(), spec_.velocity_limit);
    r.cost = c.cost;
    r.constraint = c.constraint;
  }
  r.timeout = t_ >= spec_.episode_length;
  return r;
}

}  // namespace gdcbf::envs
