// DSRL's trajectory buffer: the admission window, the thinning trigger at 1.5 x capacity, the grid
// sizes, the most recent episode of every occupied cell kept, insertion order, a rare region kept
// against a dense one, and determinism from a seed (random streams of seeds 1-20).
#include "gdcbf/experiments/trajectory_buffer.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

using namespace gdcbf::experiments;

TEST_CASE("the window admits exactly the returns inside it") {
  TrajectoryBuffer b(10, {.reward_min = 0, .reward_max = 9999, .cost_min = 0, .cost_max = 100});
  CHECK(b.offer({0, 0, 1}));
  CHECK(b.offer({5, 100, 2}));
  CHECK_FALSE(b.offer({-1e-9, 5, 3}));
  CHECK_FALSE(b.offer({5, 100 + 1e-9, 4}));
  CHECK(b.episodes().size() == 2);
  CHECK_THROWS_AS(TrajectoryBuffer(0, {}), std::invalid_argument);
  CHECK_THROWS_AS(TrajectoryBuffer(10, {}, 0.5), std::invalid_argument);
}

TEST_CASE("the grid has ceil(sqrt(capacity)) cells a side") {
  for (const auto& [cap, g] : std::map<std::size_t, std::size_t>{{1000, 32}, {1500, 39}, {2000, 45}, {3000, 55}, {5000, 71}})
    CHECK(TrajectoryBuffer(cap, {}).grid_size() == g);
}

TEST_CASE("at 1.5 x capacity the buffer keeps the newest episode of every occupied cell, in order, and no more than the capacity") {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    CAPTURE(seed);
    const std::size_t cap = 100;
    TrajectoryBuffer b(cap, {}, 1.5, seed);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> reward(300, 80), cost(40, 15);
    std::vector<EpisodeReturns> offered;
    for (std::uint64_t id = 0; id < 149; ++id) {
      offered.push_back({reward(rng), std::abs(cost(rng)), id});
      b.offer(offered.back());
    }
    REQUIRE(b.thinnings() == 0);  // 149 < 150
    offered.push_back({reward(rng), std::abs(cost(rng)), 149});
    b.offer(offered.back());
    REQUIRE(b.thinnings() == 1);
    // The grid over the 150 episodes' ranges: every occupied cell's newest member survives.
    double r_lo = 1e300, r_hi = -1e300, c_lo = 1e300, c_hi = -1e300;
    for (const auto& e : offered) r_lo = std::min(r_lo, e.reward), r_hi = std::max(r_hi, e.reward), c_lo = std::min(c_lo, e.cost), c_hi = std::max(c_hi, e.cost);
    const std::size_t g = b.grid_size();
    const auto cell = [&](const EpisodeReturns& e) {
      const auto index = [&](double x, double lo, double hi) { return std::min(g - 1, std::size_t(std::floor((x - lo) / ((hi - lo) / double(g))))); };
      return index(e.reward, r_lo, r_hi) * g + index(e.cost, c_lo, c_hi);
    };
    std::map<std::size_t, std::uint64_t> newest;
    for (const auto& e : offered) newest[cell(e)] = e.id;
    std::map<std::uint64_t, bool> kept;
    for (const auto& e : b.episodes()) kept[e.id] = true;
    int missing = 0;
    for (const auto& [c, id] : newest) missing += !kept.count(id);
    CHECK(missing == 0);
    CHECK(b.episodes().size() == std::max(cap, newest.size()));
    for (std::size_t i = 1; i < b.episodes().size(); ++i) CHECK(b.episodes()[i - 1].id < b.episodes()[i].id);
  }
}

TEST_CASE("thinning keeps a rare region that uniform subsampling would mostly lose") {
  // A dense cloud near (100, 0) and one episode in 149 at high cost: at the first thinning (750
  // episodes) a uniform cut to 500 would keep about two thirds of the six rare ones; the grid keeps
  // every one (each sits alone in its cell).
  TrajectoryBuffer b(500, {}, 1.5, 3);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 1);
  std::uint64_t id = 0;
  int rare_offered = 0;
  for (int k = 0; k < 1490 && b.thinnings() == 0; ++k) {
    if (k % 149 == 0) {
      b.offer({100 + 30 * noise(rng), 200 + 5 * double(k / 149), id++});
      ++rare_offered;
    } else {
      b.offer({100 + noise(rng), std::abs(noise(rng)), id++});
    }
  }
  REQUIRE(b.thinnings() == 1);
  int rare = 0;
  for (const auto& e : b.episodes()) rare += e.cost > 150;
  CHECK(rare_offered == 6);
  CHECK(rare == rare_offered);
  CHECK(b.episodes().size() == 500);
}

TEST_CASE("the same seed thins the same way; another seed differently") {
  const auto run = [](std::uint64_t seed) {
    TrajectoryBuffer b(50, {}, 1.5, seed);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    for (std::uint64_t id = 0; id < 400; ++id) b.offer({u(rng) * u(rng), u(rng), id});
    std::vector<std::uint64_t> ids;
    for (const auto& e : b.episodes()) ids.push_back(e.id);
    return ids;
  };
  CHECK(run(1) == run(1));
  CHECK(run(1) != run(2));
}
