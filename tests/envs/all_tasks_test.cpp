// Every built-in task: the interface's promises (sizes, finite observations, timeouts at the episode
// length, the same seed giving the same trajectory bit for bit) and the behaviour mix's risk knob
// (risk 0 data stay within the cost limit, risk 1 data exceed it, and risk buys reward).
#include "gdcbf/envs/task_registry.hpp"
#include "gdcbf/experiments/collect.hpp"

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>

using namespace gdcbf;
using namespace gdcbf::neural;
using namespace gdcbf::envs;
using namespace gdcbf::experiments;

TEST_CASE("every task keeps the interface's promises and is deterministic for a seed") {
  for (const std::string& name : task_names()) {
    CAPTURE(name);
    std::unique_ptr<Task> a = make_task(name), b = make_task(name);
    CHECK(a->name() == name);
    State oa = a->reset(17), ob = b->reset(17);
    REQUIRE(oa.size() == a->observation_size());
    CHECK(oa == ob);
    State u(a->action_size());
    bool same = true, finite = true;
    int steps = 0;
    bool ended_early = false;  // by the task's termination (an Ant that is no longer healthy)
    for (int t = 0; t < a->episode_length(); ++t) {
      for (Eigen::Index k = 0; k < u.size(); ++k) u(k) = 1.3 * std::sin(0.37 * t + double(k));  // beyond the bounds too
      const StepResult ra = a->step(u), rb = b->step(u);
      same = same && ra.observation == rb.observation && ra.reward == rb.reward && ra.cost == rb.cost;
      finite = finite && ra.observation.allFinite() && std::isfinite(ra.reward) && (ra.cost == 0 || ra.cost == 1);
      ++steps;
      if (ra.timeout || ra.terminal) {
        CHECK(ra.timeout == (t + 1 == a->episode_length()));
        CHECK_FALSE((ra.timeout && ra.terminal));
        ended_early = ra.terminal;
        break;
      }
    }
    CHECK(same);
    CHECK(finite);
    CHECK((steps == a->episode_length() || ended_early));
    // Another seed, another start.
    CHECK_FALSE(make_task(name)->reset(18) == a->reset(17));
  }
}

namespace {
Dataset collect_from(const std::string& task, std::size_t episodes, std::uint64_t seed, const std::string& mix) {
  CollectOptions o;
  o.task = task;
  o.episodes = episodes;
  o.seed = seed;
  o.mix = parse_behaviour_mix(mix);
  return collect(o);
}
}  // namespace

TEST_CASE("every task's risk knob moves its behaviour data from within the cost limit to beyond it") {
  for (const std::string& name : task_names()) {
    CAPTURE(name);
    // Fewer of the long (1000-step) episodes: the navigation tasks take about a millisecond a step.
    const std::size_t n = make_task(name)->episode_length() >= 1000 ? 4 : 6;
    const Dataset safe = collect_from(name, n, 2, "risk=0:0,noise=0:0.05,explore=0:0");
    const Dataset risky = collect_from(name, n, 2, "risk=1:1,noise=0:0.05,explore=0:0");
    const double limit = make_task(name)->cost_limit();
    const double safe_cost = safe.costs.sum() / double(n), risky_cost = risky.costs.sum() / double(n);
    MESSAGE(fmt::format("{}: mean episode cost {:.1f} at risk 0, {:.1f} at risk 1 (limit {})", name, safe_cost, risky_cost, limit));
    if (task_registration(name).behaviour_defaults.safe_at_zero_risk) CHECK(safe_cost <= limit);
    // A task whose scripted behaviour never reaches the limit says so in its registration (AntVelocity's
    // gaits that stay healthy are slow, and risk there costs control and health, not cost).
    if (!task_registration(name).behaviour_defaults.reaches_limit) continue;
    CHECK(risky_cost > limit);
    const auto safe_returns = dataset_statistics(safe), risky_returns = dataset_statistics(risky);
    // Risk buys reward: the riskier behaviour's best episode returns more. DoubleIntegrator's tracker
    // earns most at risk 4/7 (a scale of 1 on the target), so there the claim is for risk 0.57.
    if (name == "DoubleIntegrator") {
      const Dataset best = collect_from(name, n, 2, "risk=0.57:0.57,noise=0:0.05,explore=0:0");
      CHECK(dataset_statistics(best).return_max > safe_returns.return_max);
    } else if (task_registration(name).behaviour_defaults.risk_buys_reward) {
      CHECK(risky_returns.return_max > safe_returns.return_max);
    }
  }
}

TEST_CASE("every task's constraint value is positive exactly where its cost is, in the data collect writes") {
  for (const std::string& name : task_names()) {
    CAPTURE(name);
    // Safe and unsafe steps alike; of the long episodes fewer, at the riskier half of the knob.
    const bool long_episodes = make_task(name)->episode_length() >= 1000;
    const Dataset d = collect_from(name, long_episodes ? 4 : 8, 5, long_episodes ? "risk=0.5:1,noise=0:0.3,explore=0:0.3" : "risk=0:1,noise=0:0.3,explore=0:0.3");
    REQUIRE(d.constraints.size() == d.costs.size());
    Eigen::Index unsafe = 0, mismatched = -1;
    for (Eigen::Index i = 0; i < d.costs.size(); ++i) {
      unsafe += d.costs(i) > 0;
      if (mismatched < 0 && (d.constraints(i) > 0) != (d.costs(i) > 0)) mismatched = i;
    }
    INFO("first transition whose constraint sign disagrees with its cost: " << mismatched);
    CHECK(mismatched == -1);
    if (task_registration(name).behaviour_defaults.reaches_limit) CHECK(unsafe > 0);
    CHECK(d.constraints.minCoeff() < 0);
  }
}
