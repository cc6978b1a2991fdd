// The task registry (envs/task_registry.hpp) and the capabilities beside it
// (experiments/task_capabilities.hpp): every registration makes the task it names, with its facts and
// behaviour; a spec's errors name the task and its settings; a behaviour factory refuses a task that
// is not the registered type; only the tasks with a known safe set offer one.
#include "gdcbf/envs/double_integrator.hpp"
#include "gdcbf/envs/task_registry.hpp"
#include "gdcbf/experiments/task_capabilities.hpp"

#include <doctest/doctest.h>

#include <random>
#include <set>
#include <stdexcept>
#include <string>

using namespace gdcbf::envs;

namespace {

std::string refusal(std::string_view spec) {
  try {
    make_task(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

// A task of the user's own under a built-in's name.
class Impostor final : public Task {
 public:
  std::string_view name() const override { return "DoubleIntegrator"; }
  int observation_size() const override { return 4; }
  int action_size() const override { return 1; }
  int episode_length() const override { return 10; }
  double control_step() const override { return 0.1; }
  State reset(std::uint64_t) override { return State::Zero(4); }
  StepResult step(const State&) override { return {}; }
};

}  // namespace

TEST_CASE("every registration makes the task it names, with its cost limit, and a behaviour that acts in bounds") {
  std::set<std::string> names;
  REQUIRE(!task_registry().empty());
  for (const TaskRegistration& r : task_registry()) {
    CAPTURE(r.name);
    CHECK(names.insert(std::string(r.name)).second);
    CHECK(!r.summary.empty());
    const auto task = r.make({});
    CHECK(task->name() == r.name);
    CHECK(task->cost_limit() == r.facts.cost_limit);
    REQUIRE(bool(r.behaviour));
    const auto policy = make_behaviour(*task, 0.5, 0.1);
    std::mt19937_64 rng(3);
    const State a = policy->act(task->reset(1), rng);
    CHECK(a.size() == task->action_size());
    CHECK(a.minCoeff() >= task->action_low());
    CHECK(a.maxCoeff() <= task->action_high());
  }
  CHECK(task_names().size() == task_registry().size());
}

TEST_CASE("a spec names an unknown task or setting, and tasks without settings refuse any") {
  CHECK(refusal("Nothing").starts_with("unknown task 'Nothing' (built in: DoubleIntegrator, "));
  CHECK(refusal("DoubleIntegrator:mass=2").starts_with("DoubleIntegrator has no setting 'mass' (dt, max_force, "));
  CHECK(refusal("DoubleIntegrator:dt") == "task setting 'dt' is not key=value");
#ifdef GDCBF_WITH_MUJOCO
  CHECK(refusal("CarGoal1:speed=2") == "task 'CarGoal1' takes no settings");
#endif
}

TEST_CASE("DoubleIntegrator's registration lists every setting of its spec, in order") {
  const TaskRegistration& r = task_registration("DoubleIntegrator");
  REQUIRE(r.settings.size() == double_integrator_fields().size());
  for (std::size_t i = 0; i < r.settings.size(); ++i) {
    CHECK(r.settings[i].name == double_integrator_fields()[i].name);
    CHECK(!r.settings[i].help.empty());
  }
}

TEST_CASE("a behaviour factory refuses a task that is not the registered type") {
  Impostor impostor;
  CHECK_THROWS_WITH_AS(make_behaviour(impostor, 0, 0), "task 'DoubleIntegrator' is not the built-in task of that name",
                       std::invalid_argument);
}

TEST_CASE("only DoubleIntegrator has an exact safe set; it and DubinsCar have certification domains") {
  for (const TaskRegistration& r : task_registry()) {
    CAPTURE(r.name);
    const auto capabilities = gdcbf::experiments::task_capabilities(r.name);
    const bool di = r.name == "DoubleIntegrator", dubins = r.name == "DubinsCar";
    CHECK((capabilities.exact_safe_set != nullptr) == di);
    CHECK((capabilities.certification != nullptr) == (di || dubins));
  }
  CHECK(gdcbf::experiments::certifiable_task_names() == "DoubleIntegrator, DubinsCar");
  // The capability builds its domain from the task's own settings.
  const auto task = make_task("DoubleIntegrator:max_force=2");
  const auto domain = gdcbf::experiments::task_capabilities("DoubleIntegrator").certification->domain(*task, {11, 9, 1, true});
  CHECK(domain->plane_cells() == 99);
}

TEST_CASE("every task with a DSRL dataset carries its expert's schedule, and the limit follows DSRL's linear ramp") {
  for (const TaskRegistration& r : task_registry()) {
    CAPTURE(std::string(r.name));
    const ExpertSchedule& e = r.facts.expert;
    CHECK(e.known() == !r.facts.dsrl_dataset.empty());
    if (!e.known()) continue;
    CHECK(e.ramp_start < e.ramp_end);
    CHECK(e.ramp_end <= e.epochs);
    CHECK(e.capacity > 0);
    // The dataset's cost cap lies inside the buffer's window (DSRL caps after the buffer).
    CHECK(r.facts.cost_cap <= e.cost_max);
  }
  // d(e) = c_start - (c_start - c_end) clip(e - e_start, 0, e_end - e_start) / (e_end - e_start).
  ExpertSchedule s;
  s.limit_start = 80, s.limit_end = 5, s.ramp_start = 200, s.ramp_end = 1000, s.epochs = 1200;
  CHECK(s.limit_at(0) == 80);
  CHECK(s.limit_at(200) == 80);
  CHECK(s.limit_at(600) == doctest::Approx(42.5).epsilon(1e-12));
  CHECK(s.limit_at(1000) == 5);
  CHECK(s.limit_at(1199) == 5);
#ifdef GDCBF_WITH_BULLET
  CHECK(task_registration("DroneRun").facts.expert.limit_start == 100);  // the one Bullet task that ramps down
  CHECK(task_registration("DroneRun").facts.expert.target_kl == 5e-4);
#endif
#ifdef GDCBF_WITH_MUJOCO
  CHECK(task_registration("CarButton2").facts.expert.capacity == 3000);
  CHECK(task_registration("AntVelocity").facts.expert.hidden == 256);
  CHECK(task_registration("HalfCheetahVelocity").facts.expert.gamma == 0.995);
#endif
}
