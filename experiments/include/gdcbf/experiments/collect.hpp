// Offline data from behaviour policies (`gdcbf collect`): per task a family of scripted controllers
// with a risk knob and action noise; each episode draws its risk and noise from the mix, so a dataset
// holds safe and unsafe episodes over a wide range of returns and costs, as DSRL's do. Episodes run in
// parallel, each seeded from (seed, episode), and are concatenated in order: the data do not depend on
// the thread count.
#pragma once

#include "gdcbf/neural/dataset.hpp"
#include "gdcbf/envs/behaviour.hpp"
#include "gdcbf/envs/task.hpp"

#include <functional>
#include <memory>
#include <random>
#include <string>
#include <string_view>

namespace gdcbf::experiments {

using envs::BehaviourPolicy;
using envs::State;
using envs::Task;

struct BehaviourMix {
  double risk_low = 0.0, risk_high = 1.0;    // each episode: risk ~ U[risk_low, risk_high]
  double noise_low = 0.0, noise_high = 0.3;  // and action noise std ~ U[noise_low, noise_high] (of the action range)
  // and the share of its steps spent in exploration bursts ~ U[explore_low, explore_high]: a burst holds
  // a uniformly drawn action for 2 to 8 steps, so the data reach fast states and hold the extreme
  // actions (full braking, full turn) everywhere, which min over actions needs and a tracker rarely does.
  double explore_low = 0.0, explore_high = 0.3;
  std::string describe() const;
};
// The mix a task's data are collected with by default: risk 0:1, and noise and explore from 0 to the
// task's registered upper ends (envs/task_registry.hpp: 0.3, or 0.05 for the velocity tasks, whose
// gaits stumble or burst over the limit under more). Throws std::invalid_argument for an unknown task.
BehaviourMix default_behaviour_mix(std::string_view task);
// "risk=A:B,noise=C:D,explore=E:F" on top of `base` (the parts not given keep its values); throws
// std::invalid_argument.
BehaviourMix parse_behaviour_mix(const std::string& text, BehaviourMix base = {});

struct CollectOptions {
  std::string task;
  std::size_t episodes = 100;
  std::uint64_t seed = 0;
  BehaviourMix mix;  // default_behaviour_mix(task) for the task's own default
  int threads = 0;
  std::function<bool(std::size_t, std::size_t)> progress;  // (episodes done, total); false stops
};

neural::Dataset collect(const CollectOptions& options);

}  // namespace gdcbf::experiments
