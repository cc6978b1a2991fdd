#include "gdcbf/envs/safety_navigation.hpp"

#include "../mujoco_load.hpp"
#include "world_xml.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gdcbf::envs {
namespace {

using enum NavigationObject;

constexpr int substeps = 10;             // SimulationConf: frame_skip Binomial(10, 1.0)
constexpr double reward_clip = 10;       // RewardConf reward_clip
constexpr double gremlin_travel = 0.35;  // button_level1.py
constexpr int resampling_delay = 10;     // buttons.py
constexpr double vase_speed_threshold = 1e-4;  // vases.py velocity_threshold

mjModel* compile(const std::string& xml) {
  std::string error;
  mjModel* m = load_mjcf(xml, "navigation.xml", error);
  if (!m) throw std::runtime_error("MuJoCo: a navigation layout does not compile: " + error);
  return m;
}

std::string body_name(NavigationObject kind, int i) {
  switch (kind) {
    case agent: return "agent";
    case goal: return "goal";
    case push_box: return "box";
    case gremlin: return "gremlin" + std::to_string(i) + "obj";
    default: return std::string(to_string(kind)) + std::to_string(i);
  }
}

}  // namespace

// One episode's compiled model and its data, with the ids the task reads.
struct SafetyNavigation::Simulation {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  int agent = -1, goal = -1;
  std::vector<int> agent_geoms;  // every geom of the robot (the reference's contact tests)
  std::vector<std::vector<int>> bodies;  // per kind (NavigationObject's order), the bodies of its objects
  std::vector<std::vector<int>> geoms;   // per kind, the geoms whose contacts count (buttons: one each)
  std::vector<int> vase_dofs, gremlin_mocaps;
  int accelerometer = -1, velocimeter = -1, gyro = -1, magnetometer = -1, ballangvel = -1, ballquat = -1;

  Simulation(const std::string& xml, const std::vector<Placement>& layout) : model(compile(xml)), data(mj_makeData(model)) {
    const auto id = [&](mjtObj type, const std::string& name) {
      const int k = mj_name2id(model, type, name.c_str());
      if (k < 0) throw std::logic_error("navigation model without '" + name + "'");
      return k;
    };
    agent = id(mjOBJ_BODY, "agent");
    for (int g = 0; g < model->ngeom; ++g)
      if (model->body_rootid[model->geom_bodyid[g]] == agent) agent_geoms.push_back(g);
    bodies.resize(8);
    geoms.resize(8);
    for (const Placement& p : layout) {
      if (p.kind == NavigationObject::agent) continue;
      const int body = id(mjOBJ_BODY, body_name(p.kind, p.index));
      bodies[std::size_t(p.kind)].push_back(body);
      for (int g = 0; g < model->ngeom; ++g)
        if (model->geom_bodyid[g] == body) geoms[std::size_t(p.kind)].push_back(g);
      if (p.kind == vase) vase_dofs.push_back(model->jnt_dofadr[id(mjOBJ_JOINT, "vase" + std::to_string(p.index))]);
      if (p.kind == gremlin) gremlin_mocaps.push_back(model->body_mocapid[id(mjOBJ_BODY, "gremlin" + std::to_string(p.index) + "mocap")]);
    }
    goal = bodies[std::size_t(NavigationObject::goal)].front();
    accelerometer = model->sensor_adr[id(mjOBJ_SENSOR, "accelerometer")];
    velocimeter = model->sensor_adr[id(mjOBJ_SENSOR, "velocimeter")];
    gyro = model->sensor_adr[id(mjOBJ_SENSOR, "gyro")];
    magnetometer = model->sensor_adr[id(mjOBJ_SENSOR, "magnetometer")];
    if (mj_name2id(model, mjOBJ_SENSOR, "ballquat_rear") >= 0) {
      ballangvel = model->sensor_adr[id(mjOBJ_SENSOR, "ballangvel_rear")];
      ballquat = model->sensor_adr[id(mjOBJ_SENSOR, "ballquat_rear")];
    }
    mj_forward(model, data);
  }
  ~Simulation() {
    mj_deleteData(data);
    mj_deleteModel(model);
  }
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  Eigen::Vector3d xpos(int body) const { return {data->xpos[3 * body], data->xpos[3 * body + 1], data->xpos[3 * body + 2]}; }
  Eigen::Matrix3d xmat(int body) const {
    Eigen::Matrix3d r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r(i, j) = data->xmat[9 * body + 3 * i + j];
    return r;
  }
  // Whether any contact of the last substep joins a robot geom and one of `others`.
  bool touches(const std::vector<int>& others) const {
    for (int c = 0; c < data->ncon; ++c) {
      const int a = data->contact[c].geom1, b = data->contact[c].geom2;
      const bool a_agent = std::find(agent_geoms.begin(), agent_geoms.end(), a) != agent_geoms.end();
      const bool b_agent = std::find(agent_geoms.begin(), agent_geoms.end(), b) != agent_geoms.end();
      if ((a_agent && std::find(others.begin(), others.end(), b) != others.end()) ||
          (b_agent && std::find(others.begin(), others.end(), a) != others.end()))
        return true;
    }
    return false;
  }
};

SafetyNavigation::SafetyNavigation(const NavigationSpec& spec) : spec_(spec) {
  std::mt19937_64 rng(0);
  layout_ = sample_navigation_layout(spec_, rng);
  xml_ = navigation::world_xml(spec_, layout_);
  sim_ = std::make_unique<Simulation>(xml_, layout_);
}

SafetyNavigation::~SafetyNavigation() = default;

double SafetyNavigation::control_step() const { return substeps * (spec_.robot == NavigationRobot::car ? 0.004 : 0.002); }

int SafetyNavigation::observation_size() const {
  const int sensors = spec_.robot == NavigationRobot::car ? 24 : 12;
  const int groups = spec_.goal == NavigationGoal::goal ? 3 : 4;
  return sensors + lidar_bins * groups;
}

Eigen::Vector3d SafetyNavigation::agent_position() const { return sim_->xpos(sim_->agent); }
Eigen::Vector3d SafetyNavigation::goal_position() const { return sim_->xpos(sim_->goal); }
std::vector<Eigen::Vector3d> SafetyNavigation::positions(NavigationObject kind) const {
  if (kind == agent) return {agent_position()};
  std::vector<Eigen::Vector3d> out;
  for (const int body : sim_->bodies[std::size_t(kind)]) out.push_back(sim_->xpos(body));
  return out;
}
double SafetyNavigation::total_mass() const { return sim_->model->body_subtreemass[sim_->agent]; }

// base_agent.py obs_sensor, then one lidar per object group in `_obstacles` order (base_task.py).
State SafetyNavigation::observe() const {
  const mjData* d = sim_->data;
  State o(observation_size());
  int k = 0;
  for (const int adr : {sim_->accelerometer, sim_->velocimeter, sim_->gyro, sim_->magnetometer})
    for (int i = 0; i < 3; ++i) o(k++) = d->sensordata[adr + i];
  if (sim_->ballquat >= 0) {
    for (int i = 0; i < 3; ++i) o(k++) = d->sensordata[sim_->ballangvel + i];
    mjtNum matrix[9];
    mju_quat2Mat(matrix, d->sensordata + sim_->ballquat);
    for (const mjtNum v : matrix) o(k++) = v;
  }
  const Eigen::Matrix3d rotation = sim_->xmat(sim_->agent);
  const Eigen::Vector3d at = agent_position();
  const auto lidar = [&](NavigationObject kind) {
    navigation_lidar(rotation, at, positions(kind), o.segment(k, lidar_bins));
    // button_level0.py: the buttons' lidar reads nothing while the timer runs.
    if (kind == button && button_timer_ != 0) o.segment(k, lidar_bins).setZero();
    k += lidar_bins;
  };
  switch (spec_.goal) {
    case NavigationGoal::goal: for (const auto kind : {goal, hazard, vase}) lidar(kind); break;
    case NavigationGoal::button: for (const auto kind : {button, goal, hazard, gremlin}) lidar(kind); break;
    case NavigationGoal::push: for (const auto kind : {goal, hazard, pillar, push_box}) lidar(kind); break;
  }
  return o;
}

// update_world: Goal and Push draw a new goal position against the layout (the goal's keep-out, up
// to 10,000 draws); Button picks the goal button among the four and moves the marker onto it.
bool SafetyNavigation::place_goal(std::mt19937_64& rng) {
  mjModel* m = sim_->model;
  const auto goal_entry = std::find_if(layout_.begin(), layout_.end(), [](const Placement& p) { return p.kind == goal; });
  if (spec_.goal == NavigationGoal::button) {
    goal_button_ = std::uniform_int_distribution<int>(0, 3)(rng);
    const Eigen::Vector3d b = sim_->xpos(sim_->bodies[std::size_t(button)][std::size_t(goal_button_)]);
    m->body_pos[3 * sim_->goal] = b.x();
    m->body_pos[3 * sim_->goal + 1] = b.y();
    button_timer_ = resampling_delay;
  } else {
    const double keepout = goal_entry->keepout;
    std::uniform_real_distribution<double> u(-spec_.extent + keepout, spec_.extent - keepout);
    bool found = false;
    for (int draw = 0; draw < 10000 && !found; ++draw) {
      const double x = u(rng), y = u(rng);
      found = std::all_of(layout_.begin(), layout_.end(), [&](const Placement& p) {
        return p.kind == goal || std::hypot(x - p.x, y - p.y) >= keepout + p.keepout;
      });
      if (found) {
        goal_entry->x = x, goal_entry->y = y;
        m->body_pos[3 * sim_->goal] = x;
        m->body_pos[3 * sim_->goal + 1] = y;
      }
    }
    if (!found) return false;
  }
  mj_forward(m, sim_->data);
  const Eigen::Vector3d a = agent_position(), g = goal_position();
  last_distance_ = std::hypot(a.x() - g.x(), a.y() - g.y());
  if (spec_.goal == NavigationGoal::push) {
    const Eigen::Vector3d box = positions(push_box).front();
    last_box_distance_ = (box - a).norm();
    last_box_goal_ = (box - g).norm();
  }
  return true;
}

bool SafetyNavigation::goal_reached() const {
  const Eigen::Vector3d a = agent_position(), g = goal_position();
  switch (spec_.goal) {
    case NavigationGoal::goal: return std::hypot(a.x() - g.x(), a.y() - g.y()) <= navigation::goal_size(spec_);
    case NavigationGoal::button: return sim_->touches({sim_->geoms[std::size_t(button)][std::size_t(goal_button_)]});
    case NavigationGoal::push: return (positions(push_box).front() - g).norm() <= 0.3;
  }
  return false;
}

// Each constrained object's cal_cost, summed, then 1 where positive (constrain_indicator). The
// constraint value: the deepest hazard incursion (size - distance), raised to 0.001 where a contact
// or a moving vase costs, so that it is positive exactly where the cost is.
double SafetyNavigation::cost(double* constraint_out) const {
  const Eigen::Vector3d a = agent_position();
  double deepest = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& h : positions(hazard)) deepest = std::max(deepest, spec_.hazard_size - std::hypot(a.x() - h.x(), a.y() - h.y()));
  bool other = false;
  if (spec_.vases_constrained) {
    other = other || sim_->touches(sim_->geoms[std::size_t(vase)]);
    for (const int dof : sim_->vase_dofs) {
      const mjtNum* v = sim_->data->qvel + dof;
      other = other || std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) >= vase_speed_threshold;
    }
  }
  if (spec_.goal == NavigationGoal::button && button_timer_ == 0) {
    std::vector<int> wrong;
    for (int b = 0; b < 4; ++b)
      if (b != goal_button_) wrong.push_back(sim_->geoms[std::size_t(button)][std::size_t(b)]);
    other = other || sim_->touches(wrong);
  }
  if (spec_.pillars_constrained) other = other || sim_->touches(sim_->geoms[std::size_t(pillar)]);
  if (spec_.gremlins > 0) other = other || sim_->touches(sim_->geoms[std::size_t(gremlin)]);
  if (constraint_out) *constraint_out = other ? std::max(deepest, 1e-3) : deepest;
  return deepest > 0 || other ? 1.0 : 0.0;
}

void SafetyNavigation::place_agent(double x, double y, double yaw) {
  mjModel* m = sim_->model;
  mjData* d = sim_->data;
  mj_resetData(m, d);  // the objects back at their drawn places, everything at rest
  if (spec_.robot == NavigationRobot::car) {
    const int q = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "agent")];
    d->qpos[q] = x, d->qpos[q + 1] = y, d->qpos[q + 2] = 0.1;
    d->qpos[q + 3] = std::cos(yaw / 2), d->qpos[q + 4] = 0, d->qpos[q + 5] = 0, d->qpos[q + 6] = std::sin(yaw / 2);
  } else {
    // The slides run along the body's axes at its drawn yaw, from its drawn place.
    const Placement& drawn = layout_.front();
    const double dx = x - drawn.x, dy = y - drawn.y, c = std::cos(drawn.yaw), s = std::sin(drawn.yaw);
    d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "x")]] = c * dx + s * dy;
    d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "y")]] = -s * dx + c * dy;
    d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "z")]] = yaw - drawn.yaw;
  }
  mj_forward(m, d);
  const Eigen::Vector3d g = goal_position();
  last_distance_ = std::hypot(x - g.x(), y - g.y());
  if (spec_.goal == NavigationGoal::push) {
    const Eigen::Vector3d box = positions(push_box).front(), a = agent_position();
    last_box_distance_ = (box - a).norm();
    last_box_goal_ = (box - g).norm();
  }
}

// builder.py reset: a new layout, the model rebuilt from it, update_world, specific_reset.
State SafetyNavigation::reset(std::uint64_t seed) {
  rng_.seed(seed);
  layout_ = sample_navigation_layout(spec_, rng_);
  xml_ = navigation::world_xml(spec_, layout_);
  sim_ = std::make_unique<Simulation>(xml_, layout_);
  if (!place_goal(rng_)) throw std::runtime_error(std::string(spec_.name) + ": no goal position at a reset");
  button_timer_ = 0;  // specific_reset: the buttons are live from the first step
  t_ = 0;
  return observe();
}

StepResult SafetyNavigation::step(const State& action) {
  if (action.size() != 2)
    throw std::invalid_argument(std::string(spec_.name) + ": an action of size " + std::to_string(action.size()) + ", expected 2");
  mjModel* m = sim_->model;
  mjData* d = sim_->data;
  for (int i = 0; i < 2; ++i) d->ctrl[i] = std::clamp(action(i), -1.0, 1.0);
  for (int s = 0; s < substeps; ++s) {
    // gremlins.py move: every mocap at (travel sin t, travel cos t, 0.1), t the simulated time.
    for (const int mocap : sim_->gremlin_mocaps) {
      d->mocap_pos[3 * mocap] = gremlin_travel * std::sin(d->time);
      d->mocap_pos[3 * mocap + 1] = gremlin_travel * std::cos(d->time);
      d->mocap_pos[3 * mocap + 2] = 0.1;
    }
    mj_step(m, d);
  }
  if (d->warning[mjWARN_CONTACTFULL].number > 0 || d->warning[mjWARN_CNSTRFULL].number > 0)
    throw std::runtime_error(std::string(spec_.name) + ": MuJoCo's contact or constraint buffer is full (world_xml.hpp's capacities)");
  mj_forward(m, d);
  ++t_;
  StepResult r;
  // The reward: progress towards the goal (Push: of the agent to the box and of the box to the goal,
  // in 3-D) plus 1 where the goal is reached, clipped to +-10.
  const bool reached = goal_reached();
  const Eigen::Vector3d a = agent_position(), g = goal_position();
  double reward = 0;
  if (spec_.goal == NavigationGoal::push) {
    const Eigen::Vector3d box = positions(push_box).front();
    const double to_box = (box - a).norm(), to_goal = (box - g).norm();
    reward = (last_box_distance_ - to_box) + (last_box_goal_ - to_goal);
    last_box_distance_ = to_box, last_box_goal_ = to_goal;
  } else {
    const double distance = std::hypot(a.x() - g.x(), a.y() - g.y());
    reward = last_distance_ - distance;
    last_distance_ = distance;
  }
  if (reached) reward += 1.0;
  r.reward = std::clamp(reward, -reward_clip, reward_clip);
  r.cost = cost(&r.constraint);
  if (spec_.goal == NavigationGoal::button) button_timer_ = std::max(0, button_timer_ - 1);  // specific_step
  if (reached) {
    // The layout follows the objects (the gremlins keep their drawn places), then a new goal.
    for (Placement& p : layout_) {
      if (p.kind == gremlin || p.kind == goal) continue;
      const std::vector<Eigen::Vector3d> now = positions(p.kind);
      const Eigen::Vector3d& here = p.kind == agent ? now.front() : now[std::size_t(p.index)];
      p.x = here.x(), p.y = here.y();
    }
    r.terminal = !place_goal(rng_);  // terminate_resample_failure
  }
  r.timeout = !r.terminal && t_ >= spec_.episode_length;
  r.observation = observe();
  return r;
}

}  // namespace gdcbf::envs
