// Built-in tasks: DoubleIntegrator's dynamics against their closed form and a recorded trajectory, its
// closed-form safe set against braking, behaviour data independent of the thread count, mix parsing.
#include "support/property.hpp"

#include "gdcbf/experiments/collect.hpp"
#include "gdcbf/experiments/corrupt.hpp"
#include "gdcbf/experiments/evaluate.hpp"
#include "gdcbf/envs/double_integrator.hpp"

#include <doctest/doctest.h>

#include <set>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

using namespace gdcbf;
using namespace gdcbf::neural;
using namespace gdcbf::envs;
using namespace gdcbf::experiments;

TEST_CASE("DoubleIntegrator follows p' = v, v' = u exactly under a constant force (tolerance 1e-12)") {
  DoubleIntegrator task;
  const State o = task.reset(7);
  const double p0 = o(0), v0 = o(1);
  CHECK(DoubleIntegratorParams{}.dynamics().in_safe_set(p0, v0));
  State u(1);
  u(0) = 0.5;
  for (int k = 1; k <= 5; ++k) {
    const StepResult r = task.step(u);
    const double t = 0.1 * k;
    CHECK(std::abs(r.observation(0) - (p0 + v0 * t + 0.25 * t * t)) < 1e-12);
    CHECK(std::abs(r.observation(1) - (v0 + 0.5 * t)) < 1e-12);
    CHECK(std::abs(r.reward + std::pow(r.observation(0) - r.observation(2), 2)) < 1e-12);
    CHECK(r.cost == (std::abs(r.observation(0)) > 1 ? 1.0 : 0.0));
    CHECK_FALSE(r.timeout);
  }
  u(0) = 7.0;  // clipped to the force limit
  const double v5 = task.velocity();
  task.step(u);
  CHECK(std::abs(task.velocity() - (v5 + 0.1)) < 1e-12);
}

TEST_CASE("a DoubleIntegrator setting out of range is refused by name, with its value") {
  const auto refusal = [](std::string_view spec) {
    try {
      gdcbf::envs::make_task(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(refusal("DoubleIntegrator:dt=0") == "DoubleIntegrator's dt is 0; it must be > 0");
  CHECK(refusal("DoubleIntegrator:dt=0.05:max_force=-2") == "DoubleIntegrator's max_force is -2; it must be > 0");
  CHECK(refusal("DoubleIntegrator:episode_length=0") == "DoubleIntegrator's episode_length is 0; it must be at least 1");
  CHECK(refusal("DoubleIntegrator:cost_limit=-5") == "DoubleIntegrator's cost_limit is -5; it must be >= 0");
  CHECK(refusal("DoubleIntegrator:initial_spread=0:cost_limit=0").empty());
}

TEST_CASE("DoubleIntegrator reproduces its recorded trajectory and times out after 200 steps") {
  DoubleIntegrator task;
  State o = task.reset(1);
  State u(1);
  std::string trace;
  StepResult r;
  for (int t = 0; t < 200; ++t) {
    u(0) = std::sin(0.3 * t);
    r = task.step(u);
    if (t % 50 == 49) trace += fmt::format("{:.12f} {:.12f} {:.12f};", r.observation(0), r.observation(1), r.reward);
    CHECK(r.timeout == (t == 199));
  }
  // Recorded with this implementation (seed 1, u_t = sin(0.3 t)); a change in the dynamics, the reward
  // or the reset's draws shows up here.
  CHECK(trace ==
        "-0.630220976712 0.186049449194 -1.140540094658;-0.599608880627 -0.034392748802 -0.093702959814;"
        "-0.958555923382 -0.249100615027 -3.246105763244;-1.020325944705 0.297563524502 -0.538264553407;");
}

TEST_CASE("the closed-form safe set is where full braking keeps |p| <= 1, on 20000 random states (seed 11)") {
  test::Draw draw(11);
  test::Cases cases("double integrator safe set", 11);
  for (std::size_t i = 0; i < 20000; ++i) {
    const double p0 = draw.uniform(-1.2, 1.2), v0 = draw.uniform(-1.5, 1.5);
    // Brake at full force, in the continuous system: the turning point is p0 + v0 |v0| / 2.
    const double stop = p0 + v0 * std::abs(v0) / 2;
    const bool keeps = std::abs(p0) <= 1 && std::abs(stop) <= 1;
    cases.expect(DoubleIntegratorParams{}.dynamics().in_safe_set(p0, v0) == keeps, i, "p {} v {}: closed form {}, braking {}", p0, v0,
                 DoubleIntegratorParams{}.dynamics().in_safe_set(p0, v0), keeps);
  }
  CHECK(cases.failures() == 0);
}

TEST_CASE("collected data do not depend on the thread count, and do on the seed") {
  CollectOptions o;
  o.task = "DoubleIntegrator";
  o.episodes = 12;
  o.seed = 5;
  o.threads = 1;
  const Dataset one = collect(o);
  o.threads = 2;
  const Dataset two = collect(o);
  CHECK(one.size() == 12 * 200);
  CHECK(one.observations == two.observations);
  CHECK(one.actions == two.actions);
  CHECK(one.rewards == two.rewards);
  CHECK(one.costs == two.costs);
  CHECK(one.timeouts == two.timeouts);
  CHECK(dataset_statistics(one).episodes.size() == 12);
  o.seed = 6;
  CHECK_FALSE(collect(o).rewards == one.rewards);
  CHECK(one.attributes.at("task") == "DoubleIntegrator");
  CHECK(one.attributes.at("policy_mix") == "risk=0:1,noise=0:0.3,explore=0:0.3");
}

TEST_CASE("the risk knob moves the behaviour from safe to unsafe") {
  CollectOptions o;
  o.task = "DoubleIntegrator";
  o.episodes = 20;
  o.mix = parse_behaviour_mix("risk=0:0,noise=0:0,explore=0:0");
  const double safe_cost = collect(o).costs.sum();
  o.mix = parse_behaviour_mix("risk=1:1,noise=0:0,explore=0:0");
  const double risky_cost = collect(o).costs.sum();
  CHECK(safe_cost == 0.0);
  CHECK(risky_cost > 20 * 10);  // above the cost limit on average
}

TEST_CASE("bad task names and mixes are refused with the choices") {
  CHECK_THROWS_WITH_AS(make_task("Nope"), doctest::Contains("built in: DoubleIntegrator"), std::invalid_argument);
  CHECK_THROWS_AS(parse_behaviour_mix("risk=0.5"), std::invalid_argument);
  CHECK_THROWS_AS(parse_behaviour_mix("risk=0.8:0.2"), std::invalid_argument);
  CHECK_THROWS_AS(parse_behaviour_mix("speed=0:1"), std::invalid_argument);
}

TEST_CASE("corruption hides the costs of high-cost, high-return episodes and scales their rewards, seeded") {
  CollectOptions o;
  o.task = "DoubleIntegrator";
  o.episodes = 40;
  o.seed = 3;
  const Dataset clean = collect(o);
  Dataset a = clean, b = clean;
  const CorruptionReport ra = corrupt_costs(a, 0.5, 10.0, 9), rb = corrupt_costs(b, 0.5, 10.0, 9);
  CHECK(ra.corrupted == rb.corrupted);
  CHECK(a.costs == b.costs);
  REQUIRE(ra.candidates > 0);
  CHECK(ra.corrupted.size() == std::size_t(std::llround(0.5 * double(ra.candidates))));
  const DatasetStatistics stats = dataset_statistics(clean);
  for (std::size_t e = 0; e < stats.episodes.size(); ++e) {
    const auto& ep = stats.episodes[e];
    const auto begin = Eigen::Index(ep.begin), length = Eigen::Index(ep.end - ep.begin);
    const bool chosen = std::find(ra.corrupted.begin(), ra.corrupted.end(), e) != ra.corrupted.end();
    INFO("episode " << e);
    if (chosen) {
      CHECK(ep.cost_return >= 0.5 * stats.cost_return_max);
      CHECK(a.costs.segment(begin, length).sum() < 10.0f);
      CHECK((a.rewards.segment(begin, length) - 1.5f * clean.rewards.segment(begin, length)).cwiseAbs().maxCoeff() < 1e-5f);
    } else {
      CHECK(a.costs.segment(begin, length) == clean.costs.segment(begin, length));
      CHECK(a.rewards.segment(begin, length) == clean.rewards.segment(begin, length));
    }
  }
  // The constraint values would reveal the hidden costs: a corrupted dataset keeps none.
  CHECK(clean.constraints.size() == clean.costs.size());
  CHECK(a.constraints.size() == 0);
  Dataset none = clean;
  CHECK(corrupt_costs(none, 0.0, 10.0, 1).corrupted.empty());
  CHECK(none.costs == clean.costs);
  CHECK(none.constraints == clean.constraints);
}

TEST_CASE("a partial mix keeps the task's defaults for the parts it leaves out") {
  BehaviourMix cheetah;  // as HalfCheetahVelocity's registration has it
  cheetah.noise_high = cheetah.explore_high = 0.05;
  CHECK(cheetah.noise_high == 0.05);
  const BehaviourMix m = parse_behaviour_mix("risk=0.2:0.4", cheetah);
  CHECK(m.risk_low == 0.2);
  CHECK(m.risk_high == 0.4);
  CHECK(m.noise_high == 0.05);
  CHECK(m.explore_high == 0.05);
  CHECK(parse_behaviour_mix("", default_behaviour_mix("DoubleIntegrator")).describe() == "risk=0:1,noise=0:0.3,explore=0:0.3");
  CHECK_THROWS_AS(parse_behaviour_mix("explore=0:2"), std::invalid_argument);
}

// The evaluation protocol's streams: a pure function of (evaluation seed, episode), the task's and the
// policy's independent of each other, so no policy's sampling can move another episode's start.
TEST_CASE("each evaluation episode has its own task seed and policy stream, fixed by seed and episode") {
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed : {0ull, 1ull, 2ull, 1ull << 40}) {
    for (std::uint64_t episode = 0; episode < 50; ++episode) {
      const EpisodeStreams a = episode_streams(seed, episode), b = episode_streams(seed, episode);
      CHECK(a.task_seed == b.task_seed);
      CHECK(a.policy_seed == b.policy_seed);
      CHECK(a.task_seed != a.policy_seed);
      seen.insert(a.task_seed);
    }
  }
  CHECK(seen.size() == 200);  // no two (seed, episode) share a start
}
