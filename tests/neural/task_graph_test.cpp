// The plan of a training step's task graph (neural/src/task_graph.hpp): every task once, never a
// deadlock, on random graphs and teams; the lengths it reaches on graphs whose best plan is known;
// and the stamps by which one thread waits for another's task.
#include "support/property.hpp"

#include "task_graph.hpp"

#include <doctest/doctest.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <stdexcept>
#include <vector>

using namespace gdcbf;
using namespace gdcbf::neural;

namespace {

// Which thread runs each task of a plan; -1 for a task it leaves out, -2 for one it lists twice.
std::vector<int> threads_of(const TaskGraph& graph, const std::vector<std::vector<int>>& plan) {
  std::vector<int> thread(graph.size(), -1);
  for (std::size_t k = 0; k < plan.size(); ++k)
    for (int t : plan[k]) thread[std::size_t(t)] = thread[std::size_t(t)] == -1 ? int(k) : -2;
  return thread;
}

}  // namespace

TEST_CASE("a plan lists every task once, and its threads, run for real, never wait for each other forever") {
  constexpr std::uint64_t seed = 5;
  test::Draw draw(seed);
  test::Cases cases("plans of random task graphs", seed);
  for (std::size_t k = 0; k < 300; ++k) {
    TaskGraph graph;
    const std::size_t n = 1 + draw.index(60);
    for (std::size_t t = 0; t < n; ++t) {
      std::vector<int> after;
      for (std::size_t d = 0; d < t; ++d)
        if (draw.index(8) == 0) after.push_back(int(d));
      graph.add(draw.coin() ? 0.0 : draw.uniform(0.0, 10.0), after);
    }
    std::vector<bool> pinned(n, false);
    for (std::size_t t = 0; t < n; ++t)  // homes: some later task that waits for it; some tasks pinned there
      for (std::size_t h = t + 1; h < n; ++h)
        if (std::find(graph.after[h].begin(), graph.after[h].end(), int(t)) != graph.after[h].end() && draw.coin()) {
          pinned[t] = draw.index(4) == 0;
          graph.set_home(int(t), int(h), pinned[t] ? std::numeric_limits<double>::infinity() : graph.cost[t] * draw.uniform(1.0, 2.0));
          break;
        }
    const int team = int(1 + draw.index(4));
    const auto plan = plan_task_graph(graph, team);
    const std::vector<int> thread = threads_of(graph, plan);
    cases.expect(plan.size() == std::size_t(team) && std::all_of(thread.begin(), thread.end(), [](int x) { return x >= 0; }), k,
                 "{} tasks on {} threads: a task missing or listed twice", n, team);
    for (std::size_t t = 0; t < n; ++t)
      cases.expect(!pinned[t] || thread[t] == thread[std::size_t(graph.home[t])], k, "{} tasks on {} threads: task {} away from its home {}",
                   n, team, t, graph.home[t]);
    double length = -1;
    try {
      length = plan_length(graph, plan);
    } catch (const std::logic_error&) {
    }
    // Some thread always runs a task (the first unfinished one in the order the threads share can
    // run): at most the costs' sum, each task at its dearer cost.
    double total = 0, dearest = 0;
    for (std::size_t t = 0; t < n; ++t) total += graph.cost[t], dearest += pinned[t] ? graph.cost[t] : graph.away_cost[t];
    cases.expect(length >= total / team * (1 - 1e-12) && length <= dearest * (1 + 1e-12), k,
                 "{} tasks on {} threads: length {}, costs {} ({} at most)", n, team, length, total, dearest);
    // The same plan on a real team: each task checks that what it waits for is done.
    std::vector<std::atomic<int>> done(n);
    std::atomic<int> early{0};
    TaskStamps stamps(n);
    const std::uint32_t epoch = stamps.next_epoch();
#pragma omp parallel num_threads(team)
    if (std::size_t(omp_get_thread_num()) < plan.size())
      for (int t : plan[std::size_t(omp_get_thread_num())]) {
        for (int d : graph.after[std::size_t(t)]) stamps.await(d, epoch, true);
        for (int d : graph.after[std::size_t(t)]) early += done[std::size_t(d)].load() == 0;
        done[std::size_t(t)] = 1;
        stamps.finish(t, epoch);
      }
    cases.expect(early == 0, k, "{} tasks on {} threads: {} ran before what they wait for", n, team, early.load());
  }
  CHECK(cases.failures() == 0);
}

TEST_CASE("the plan's length is known where the best plan is: independent chains, and passes before larger updates") {
  SUBCASE("two chains, one per thread") {
    TaskGraph g;
    const int a = g.add(1, {}), b = g.add(1, {});
    g.add(1, {g.add(1, {a})});
    g.add(1, {g.add(1, {b})});
    CHECK(plan_length(g, plan_task_graph(g, 2)) == doctest::Approx(3).epsilon(1e-12));
    CHECK(plan_length(g, plan_task_graph(g, 1)) == doctest::Approx(6).epsilon(1e-12));
  }
  SUBCASE("seven updates of cost 4, each after two passes of cost 1: 42 in all, 21 a thread") {
    // Passes first on both threads, then the updates, would take 7 + 16 = 23: an odd count of equal
    // updates cannot end together. The plan moves passes to the thread with fewer updates.
    TaskGraph g;
    std::vector<int> passes;
    for (int i = 0; i < 14; ++i) passes.push_back(g.add(1, {}));
    for (int u = 0; u < 7; ++u) g.add(4, {passes[std::size_t(2 * u)], passes[std::size_t(2 * u + 1)]});
    CHECK(plan_length(g, plan_task_graph(g, 2)) == doctest::Approx(21).epsilon(1e-12));
  }
  SUBCASE("a pass runs on its update's thread when it costs more anywhere else, even 1.5 times") {
    TaskGraph g;
    std::vector<int> passes;
    for (int i = 0; i < 4; ++i) passes.push_back(g.add(1, {}));
    const int u0 = g.add(4, {passes[0], passes[1]}), u1 = g.add(4, {passes[2], passes[3]});
    for (int i = 0; i < 4; ++i) g.set_home(passes[std::size_t(i)], i < 2 ? u0 : u1, 1.5);
    const auto plan = plan_task_graph(g, 2);
    const std::vector<int> thread = threads_of(g, plan);
    CHECK(plan_length(g, plan) == doctest::Approx(6).epsilon(1e-12));
    CHECK(thread[0] == thread[std::size_t(u0)]);
    CHECK(thread[1] == thread[std::size_t(u0)]);
    CHECK(thread[2] == thread[std::size_t(u1)]);
    CHECK(thread[3] == thread[std::size_t(u1)]);
  }
}

TEST_CASE("a graph and a plan that are not well formed are refused") {
  TaskGraph g;
  CHECK_THROWS_WITH_AS(g.add(1, {0}), "a task can wait only for a task added before it", std::invalid_argument);
  const int a = g.add(1, {}), b = g.add(1, {a}), c = g.add(1, {}), d = g.add(1, {c});
  CHECK_THROWS_WITH_AS(g.set_home(b, a, 2), "a task's home is a task added after it", std::invalid_argument);
  CHECK_THROWS_WITH_AS(g.set_home(a, b, 0.5), "a task costs at least as much away from its home as at home", std::invalid_argument);
  // Thread 0 waits (before b) for a, behind d on thread 1, which waits for c, behind b on thread 0.
  CHECK_THROWS_AS(plan_length(g, {{b, c}, {d, a}}), std::logic_error);
  CHECK(plan_length(g, {{a, b}, {c, d}}) == doctest::Approx(2).epsilon(1e-12));
}

TEST_CASE("a stamp carries what its task wrote to the thread that waits for it, spinning or sleeping, step after step") {
  constexpr int tasks = 64, steps = 200;
  for (const bool spin : {true, false}) {
    INFO("spin " << spin);
    TaskStamps stamps(tasks);
    std::vector<long> value(tasks, 0);
    long wrong = 0;
    int team = 0;
    for (int step = 1; step <= steps; ++step) {
      const std::uint32_t epoch = stamps.next_epoch();
#pragma omp parallel num_threads(2)
      {
        if (omp_get_thread_num() == 0) {
          team = omp_get_num_threads();
          for (int t = 0; t < tasks; ++t) {
            value[std::size_t(t)] = long(step) * 1000 + t;  // plain writes, published by finish
            stamps.finish(t, epoch);
          }
        } else if (omp_get_num_threads() == 2) {
          for (int t = tasks - 1; t >= 0; --t) {
            stamps.await(t, epoch, spin);
            wrong += value[std::size_t(t)] != long(step) * 1000 + t;
          }
        }
      }
    }
    REQUIRE(team == 2);
    CHECK(wrong == 0);
  }
  // A copy starts afresh: its stamps pass for no epoch of the original's.
  TaskStamps a(3);
  const std::uint32_t epoch = a.next_epoch();
  a.finish(0, epoch);
  TaskStamps b = a;
  CHECK(b.size() == 3);
  CHECK(b.next_epoch() == 1);
}
