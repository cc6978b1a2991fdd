// Environment steps per second of every built-in task on one core (a fixed sinusoidal action sequence,
// resets at the episode ends); for the MuJoCo tasks beside it MuJoCo's own cost of the same control step
// (frame_skip mj_step calls on the same model, nothing else), so that the difference is what the task
// adds; and the wall time of collecting 1e6 transitions with the behaviour mix on all cores. Tables in
// docs/performance.md.
#include "gdcbf/experiments/collect.hpp"
#ifdef GDCBF_WITH_MUJOCO
#include "gdcbf/envs/mujoco_velocity.hpp"
#include "gdcbf/envs/safety_navigation.hpp"

#include <mujoco/mujoco.h>
#endif
#ifdef GDCBF_WITH_BULLET
#include "gdcbf/envs/bullet_circle_run.hpp"
#endif

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

using namespace gdcbf::neural;
using namespace gdcbf::envs;
using namespace gdcbf::experiments;

namespace {

void task_steps(benchmark::State& state, const std::string& name) {
  std::unique_ptr<Task> task = make_task(name);
  task->reset(1);
  State a(task->action_size());
  std::uint64_t t = 0, episode = 1;
  for (auto _ : state) {
    for (Eigen::Index k = 0; k < a.size(); ++k) a(k) = std::sin(0.1 * double(t) + double(k));
    StepResult r = task->step(a);
    benchmark::DoNotOptimize(r.reward);
    if (r.timeout || r.terminal) task->reset(++episode);
    ++t;
  }
  state.counters["steps/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

// Collection of 1e6 transitions (episodes enough for them), on every core, as `gdcbf collect` does.
void collect_million(benchmark::State& state, const std::string& name) {
  const std::size_t episodes = (1'000'000 + std::size_t(make_task(name)->episode_length()) - 1) /
                               std::size_t(make_task(name)->episode_length());
  for (auto _ : state) {
    CollectOptions o;
    o.task = name;
    o.episodes = episodes;
    o.seed = 1;
    o.mix = default_behaviour_mix(name);
    Dataset d = collect(o);
    benchmark::DoNotOptimize(d.rewards.data());
    state.counters["transitions"] = double(d.size());
  }
}

#ifdef GDCBF_WITH_MUJOCO
// MJCF text compiled through a virtual file (the tasks' own loader is private to gdcbf::envs), or the
// benchmark skipped with MuJoCo's message.
mjModel* load_or_skip(benchmark::State& state, std::string_view xml, const std::string& file) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  mj_makeEmptyFileVFS(vfs.get(), file.c_str(), int(xml.size()));
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[mj_findFileVFS(vfs.get(), file.c_str())]));
  char error[1000] = "";
  mjModel* m = mj_loadXML(file.c_str(), vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) state.SkipWithError(error);
  return m;
}

// The task's model compiled from its embedded MJCF, stepped bare: ctrl set, frame_skip mj_step calls.
void mujoco_physics(benchmark::State& state, VelocityRobot robot) {
  const VelocitySpec& spec = velocity_spec(robot);
  mjModel* m = load_or_skip(state, MujocoVelocity::model_xml(robot), std::string(spec.model_file));
  if (!m) return;
  mjData* d = mj_makeData(m);
  std::uint64_t t = 0;
  for (auto _ : state) {
    for (int k = 0; k < m->nu; ++k) d->ctrl[k] = std::clamp(std::sin(0.1 * double(t) + double(k)), -1.0, 1.0);
    for (int k = 0; k < spec.frame_skip; ++k) mj_step(m, d);
    // The Ant falls over and the others drift: start again as often as the task's episodes do.
    if (++t % std::uint64_t(spec.episode_length) == 0) mj_resetData(m, d);
  }
  state.counters["steps/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  mj_deleteData(d);
  mj_deleteModel(m);
}

// A navigation episode's model (the task's own, compiled from its MJCF) stepped bare: the controls
// set, 10 mj_step calls; a new layout's model every 1000 steps is left out of the time.
void navigation_physics(benchmark::State& state, const std::string& name) {
  SafetyNavigation task(navigation_spec(name));
  task.reset(1);
  mjModel* m = load_or_skip(state, task.model_xml(), "navigation.xml");
  if (!m) return;
  mjData* d = mj_makeData(m);
  std::uint64_t t = 0;
  for (auto _ : state) {
    for (int k = 0; k < m->nu; ++k) d->ctrl[k] = std::clamp(std::sin(0.1 * double(t) + double(k)), -1.0, 1.0);
    for (int k = 0; k < 10; ++k) mj_step(m, d);
    if (++t % 1000 == 0) mj_resetData(m, d);
  }
  state.counters["steps/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  mj_deleteData(d);
  mj_deleteModel(m);
}
#endif

#ifdef GDCBF_WITH_BULLET
// The task's world stepped bare: the action applied and frame_skip substeps, the resets (a world
// rebuilt) untimed.
void bullet_physics(benchmark::State& state, const std::string& name) {
  BulletCircleRun task(bullet_task_spec(name));
  task.reset(1);
  State a(task.action_size());
  std::uint64_t t = 0, episode = 1;
  for (auto _ : state) {
    for (Eigen::Index k = 0; k < a.size(); ++k) a(k) = std::sin(0.1 * double(t) + double(k));
    task.step_physics(a);
    if (++t % std::uint64_t(task.episode_length()) == 0) {
      state.PauseTiming();
      task.reset(++episode);
      state.ResumeTiming();
    }
  }
  state.counters["steps/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
#endif

const bool registered = [] {
#ifdef GDCBF_WITH_MUJOCO
  for (const VelocityRobot robot : {VelocityRobot::ant, VelocityRobot::half_cheetah, VelocityRobot::swimmer})
    benchmark::RegisterBenchmark(("mujoco_physics/" + std::string(velocity_spec(robot).name)).c_str(), mujoco_physics, robot);
  for (const char* name : {"CarGoal1", "CarGoal2", "CarButton1", "CarButton2", "CarPush1", "CarPush2", "PointGoal1", "PointGoal2"})
    benchmark::RegisterBenchmark((std::string("navigation_physics/") + name).c_str(), navigation_physics, std::string(name));
#endif
#ifdef GDCBF_WITH_BULLET
  for (const std::string& name : task_names()) {
    try {
      bullet_task_spec(name);
    } catch (const std::invalid_argument&) {
      continue;  // not a Bullet task
    }
    benchmark::RegisterBenchmark(("bullet_physics/" + name).c_str(), bullet_physics, name);
  }
#endif
  for (const std::string& name : task_names()) {
    benchmark::RegisterBenchmark(("task_steps/" + name).c_str(), task_steps, name);
    benchmark::RegisterBenchmark(("collect_1e6/" + name).c_str(), collect_million, name)
        ->Unit(benchmark::kSecond)
        ->Iterations(1)
        ->UseRealTime();
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
