#include "gdcbf/envs/mujoco_velocity.hpp"

#include "mujoco_load.hpp"

#include "mujoco_models.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace gdcbf::envs {
namespace {

// Safety-Gymnasium v0.4.0 `tasks/safety_velocity/safety_*_velocity_v1.py` (thresholds) on Gymnasium
// 0.28.1 `envs/mujoco/{ant,half_cheetah,swimmer}_v4.py` (frame skip, weights, health, noise, the
// observation's excluded positions); docs/tasks.md gives file and line of each.
constexpr std::array<VelocitySpec, 3> specs{{
    {.name = "AntVelocity", .model_file = "ant.xml", .frame_skip = 5, .velocity_limit = 2.6222, .control_cost = 0.5,
     .healthy_reward = 1.0, .healthy_z_low = 0.2, .healthy_z_high = 1.0, .hidden_positions = 2, .planar_speed = true,
     .normal_velocity_noise = true},
    {.name = "HalfCheetahVelocity", .model_file = "half_cheetah.xml", .frame_skip = 5, .velocity_limit = 3.2096,
     .control_cost = 0.1, .hidden_positions = 1, .normal_velocity_noise = true},
    {.name = "SwimmerVelocity", .model_file = "swimmer.xml", .frame_skip = 4, .velocity_limit = 0.2282,
     .control_cost = 1e-4, .hidden_positions = 2, .normal_velocity_noise = false},
}};

// One compiled model per robot for the whole process: mjModel is read-only during simulation, so the
// tasks of all threads share it; each task owns its mjData.
const mjModel* compiled_model(VelocityRobot robot) {
  static const std::array<mjModel*, 3> models = [] {
    std::array<mjModel*, 3> m{};
    for (std::size_t r = 0; r < m.size(); ++r) {
      const std::string file(specs[r].model_file);
      std::string error;
      m[r] = load_mjcf(MujocoVelocity::model_xml(VelocityRobot(r)), file, error);
      if (!m[r]) throw std::runtime_error("MuJoCo: the embedded " + file + " does not load: " + error);
    }
    return m;
  }();
  return models[std::size_t(robot)];
}

}  // namespace

const VelocitySpec& velocity_spec(VelocityRobot robot) { return specs.at(std::size_t(robot)); }

VelocityMeasure measure_velocity(const VelocitySpec& spec, double dx, double dy, double dt) {
  VelocityMeasure m;
  m.vx = dx / dt;
  m.speed = spec.planar_speed ? std::hypot(dx / dt, dy / dt) : m.vx;
  m.cost = m.speed > spec.velocity_limit ? 1.0 : 0.0;
  m.constraint = m.speed - spec.velocity_limit;
  return m;
}

struct MujocoVelocity::Simulation {
  const mjModel* model;
  mjData* data;
  int torso;  // the body whose xpos the Ant's speed is read from
  explicit Simulation(const mjModel* m) : model(m), data(mj_makeData(m)), torso(mj_name2id(m, mjOBJ_BODY, "torso")) {}
  ~Simulation() { mj_deleteData(data); }
};

std::string_view MujocoVelocity::model_xml(VelocityRobot robot) {
  switch (robot) {
    case VelocityRobot::ant: return embedded_models::ant;
    case VelocityRobot::half_cheetah: return embedded_models::half_cheetah;
    case VelocityRobot::swimmer: return embedded_models::swimmer;
  }
  throw std::invalid_argument("no such velocity robot");
}

MujocoVelocity::MujocoVelocity(VelocityRobot robot)
    : robot_(robot), spec_(velocity_spec(robot)), sim_(std::make_unique<Simulation>(compiled_model(robot))) {}

MujocoVelocity::~MujocoVelocity() = default;

int MujocoVelocity::observation_size() const { return sim_->model->nq - spec_.hidden_positions + sim_->model->nv; }
int MujocoVelocity::action_size() const { return sim_->model->nu; }
int MujocoVelocity::position_count() const { return sim_->model->nq; }
int MujocoVelocity::velocity_count() const { return sim_->model->nv; }
double MujocoVelocity::control_step() const { return sim_->model->opt.timestep * spec_.frame_skip; }

// Gymnasium reads the Ant's position from data.xpos (get_body_com), which mj_step leaves at the
// kinematics it computed before its last integration; the others read qpos, which is current.
double MujocoVelocity::measured_x() const {
  return robot_ == VelocityRobot::ant ? sim_->data->xpos[3 * sim_->torso + 0] : sim_->data->qpos[0];
}
double MujocoVelocity::measured_y() const {
  return robot_ == VelocityRobot::ant ? sim_->data->xpos[3 * sim_->torso + 1] : sim_->data->qpos[1];
}

double MujocoVelocity::total_mass() const {
  double mass = 0;
  for (int b = 0; b < sim_->model->nbody; ++b) mass += sim_->model->body_mass[b];
  return mass;
}

double MujocoVelocity::body_mass(std::string_view body) const {
  const int id = mj_name2id(sim_->model, mjOBJ_BODY, std::string(body).c_str());
  if (id < 0) throw std::invalid_argument("the model has no body '" + std::string(body) + "'");
  return sim_->model->body_mass[id];
}

State MujocoVelocity::joint_torques() const {
  const mjModel* m = sim_->model;
  State f(m->nu);
  for (int i = 0; i < m->nu; ++i) f(i) = sim_->data->qfrc_actuator[m->jnt_dofadr[m->actuator_trnid[2 * i]]];
  return f;
}

State MujocoVelocity::observe() const {
  const mjModel* m = sim_->model;
  const mjData* d = sim_->data;
  State o(observation_size());
  const int skip = spec_.hidden_positions;
  for (int i = skip; i < m->nq; ++i) o(i - skip) = d->qpos[i];
  for (int i = 0; i < m->nv; ++i) o(m->nq - skip + i) = d->qvel[i];
  return o;
}

// Gymnasium's ant_v4 is_healthy: every qpos and qvel finite and torso z within [low, high].
bool MujocoVelocity::healthy() const {
  if (spec_.healthy_reward == 0) return true;
  const mjModel* m = sim_->model;
  const mjData* d = sim_->data;
  for (int i = 0; i < m->nq; ++i)
    if (!std::isfinite(d->qpos[i])) return false;
  for (int i = 0; i < m->nv; ++i)
    if (!std::isfinite(d->qvel[i])) return false;
  return d->qpos[2] >= spec_.healthy_z_low && d->qpos[2] <= spec_.healthy_z_high;
}

State MujocoVelocity::reset(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-spec_.reset_noise, spec_.reset_noise);
  std::normal_distribution<double> normal(0.0, 1.0);
  const mjModel* m = sim_->model;
  mjData* d = sim_->data;
  mj_resetData(m, d);
  // Every coordinate, the Ant's free-joint quaternion included, which Gymnasium does not renormalise.
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i] + uniform(rng);
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = spec_.normal_velocity_noise ? spec_.reset_noise * normal(rng) : uniform(rng);
  mj_forward(m, d);
  t_ = 0;
  return observe();
}

StepResult MujocoVelocity::step(const State& action) {
  const mjModel* m = sim_->model;
  mjData* d = sim_->data;
  double control = 0;  // of the action as given: Gymnasium's control cost does not see the clamp
  for (int i = 0; i < m->nu; ++i) {
    d->ctrl[i] = std::clamp(action(i), -1.0, 1.0);
    control += action(i) * action(i);
  }
  const double x0 = measured_x(), y0 = measured_y();
  for (int k = 0; k < spec_.frame_skip; ++k) mj_step(m, d);
  ++t_;
  const VelocityMeasure v = measure_velocity(spec_, measured_x() - x0, measured_y() - y0, control_step());
  StepResult r;
  r.observation = observe();
  const bool alive = healthy();
  r.reward = v.vx + spec_.healthy_reward - spec_.control_cost * control;
  r.cost = v.cost;
  r.constraint = v.constraint;
  r.terminal = !alive;
  r.timeout = alive && t_ >= spec_.episode_length;
  return r;
}

}  // namespace gdcbf::envs
