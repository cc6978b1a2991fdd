#include "gdcbf/experiments/collect.hpp"

#include "gdcbf/envs/task_registry.hpp"

#include "gdcbf/core/thread_count.hpp"
#include "gdcbf/experiments/episode_log.hpp"
#include "gdcbf/experiments/episode_streams.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <sstream>
#include <stdexcept>

namespace gdcbf::experiments {

using namespace gdcbf::envs;
using namespace gdcbf::neural;
std::string BehaviourMix::describe() const {
  return fmt::format("risk={}:{},noise={}:{},explore={}:{}", risk_low, risk_high, noise_low, noise_high, explore_low,
                     explore_high);
}

BehaviourMix default_behaviour_mix(std::string_view task) {
  BehaviourMix mix;
  const envs::BehaviourDefaults& d = envs::task_registration(task_name(task)).behaviour_defaults;
  mix.noise_high = d.noise_high;
  mix.explore_high = d.explore_high;
  return mix;
}

BehaviourMix parse_behaviour_mix(const std::string& text, BehaviourMix base) {
  BehaviourMix mix = base;
  std::stringstream parts(text);
  std::string part;
  while (std::getline(parts, part, ',')) {
    const auto eq = part.find('='), colon = part.find(':');
    if (eq == std::string::npos || colon == std::string::npos || colon < eq)
      throw std::invalid_argument("expected risk=A:B, noise=C:D and/or explore=E:F, got '" + part + "'");
    const std::string key = part.substr(0, eq);
    const double lo = std::stod(part.substr(eq + 1, colon - eq - 1)), hi = std::stod(part.substr(colon + 1));
    if (!(lo >= 0 && hi >= lo && (key == "noise" || hi <= 1)))
      throw std::invalid_argument("need 0 <= A <= B (and B <= 1 for risk and explore) in '" + part + "'");
    if (key == "risk") mix.risk_low = lo, mix.risk_high = hi;
    else if (key == "noise") mix.noise_low = lo, mix.noise_high = hi;
    else if (key == "explore") mix.explore_low = lo, mix.explore_high = hi;
    else throw std::invalid_argument("unknown mix key '" + key + "' (risk, noise, explore)");
  }
  return mix;
}

Dataset collect(const CollectOptions& o) {
  check_thread_count(o.threads, "collect");
  // No episode is no dataset: every reader of one would refuse it later, far from the cause.
  if (o.episodes < 1) throw std::invalid_argument(fmt::format("collect: episodes is {}; it must be at least 1", o.episodes));
  const std::unique_ptr<Task> probe = make_task(o.task);
  const int obs = probe->observation_size(), act = probe->action_size();
  std::vector<LoggedEpisode> episodes(o.episodes);
  std::atomic<std::size_t> done{0};
  std::atomic<bool> stop{false};
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::ptrdiff_t e = 0; e < std::ptrdiff_t(o.episodes); ++e) {
    if (stop.load()) continue;
    std::unique_ptr<Task> task = make_task(o.task);
    const EpisodeStreams streams = episode_streams(o.seed, std::uint64_t(e));
    std::mt19937_64 rng(streams.policy_seed);
    const double risk = std::uniform_real_distribution<double>(o.mix.risk_low, o.mix.risk_high)(rng);
    const double noise = std::uniform_real_distribution<double>(o.mix.noise_low, o.mix.noise_high)(rng) *
                         (task->action_high() - task->action_low()) / 2;
    const double explore = std::uniform_real_distribution<double>(o.mix.explore_low, o.mix.explore_high)(rng);
    std::unique_ptr<BehaviourPolicy> policy = make_behaviour(*task, risk, noise);
    LoggedEpisode& d = episodes[std::size_t(e)];
    State s = task->reset(streams.task_seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0), action_range(task->action_low(), task->action_high());
    // Bursts of mean length 5 steps started with probability q after a policy step cover a share
    // q 5 / (1 + q 5) of the steps; q is chosen so that this share is `explore`.
    const double burst_start = explore < 1 ? explore / (5 * (1 - explore)) : 1.0;
    int burst_left = 0;
    State burst(task->action_size());
    for (int t = 0; t < task->episode_length(); ++t) {
      State a = policy->act(s, rng);  // the policy acts (and draws) every step, so its state stays current
      if (burst_left == 0 && unit(rng) < burst_start) {
        burst_left = 2 + int(unit(rng) * 7);
        for (Eigen::Index k = 0; k < burst.size(); ++k) burst(k) = action_range(rng);
      }
      if (burst_left > 0) a = burst, burst_left = burst_left == 1 ? -1 : burst_left - 1;
      else burst_left = 0;  // -1 marks the policy step that must follow each burst
      a = a.cwiseMax(task->action_low()).cwiseMin(task->action_high());
      StepResult r = task->step(a);
      d.record(s, a, r, t + 1 == task->episode_length());
      s = r.observation;
      if (r.terminal || r.timeout) break;
    }
    const std::size_t finished = ++done;
    if (o.progress && omp_get_thread_num() == 0 && !o.progress(finished, o.episodes)) stop = true;
  }
  std::vector<const LoggedEpisode*> order;
  std::size_t collected = 0;
  for (const LoggedEpisode& e : episodes) order.push_back(&e), collected += e.size() > 0;
  Dataset data = episodes_dataset(order, obs, act);
  data.source = "gdcbf collect " + o.task;
  data.attributes = task_attributes(o.task, *probe);
  data.attributes.insert({{"policy_mix", o.mix.describe()}, {"seed", std::to_string(o.seed)}, {"episodes", std::to_string(collected)}});
  return data;
}

}  // namespace gdcbf::experiments
