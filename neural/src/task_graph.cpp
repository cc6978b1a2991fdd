#include "task_graph.hpp"

#include <algorithm>
#include <stdexcept>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace gdcbf::neural {

int TaskGraph::add(double task_cost, std::vector<int> waits_for) {
  for (int t : waits_for)
    if (t < 0 || std::size_t(t) >= size()) throw std::invalid_argument("a task can wait only for a task added before it");
  cost.push_back(task_cost);
  after.push_back(std::move(waits_for));
  home.push_back(-1);
  away_cost.push_back(task_cost);
  return int(size()) - 1;
}

void TaskGraph::set_home(int task, int home_task, double cost_away_from_home) {
  if (task < 0 || home_task <= task || std::size_t(home_task) >= size())
    throw std::invalid_argument("a task's home is a task added after it");
  if (!(cost_away_from_home >= cost[std::size_t(task)]))
    throw std::invalid_argument("a task costs at least as much away from its home as at home");
  home[std::size_t(task)] = home_task;
  away_cost[std::size_t(task)] = cost_away_from_home;
}

double TaskGraph::cost_on(std::size_t task, std::size_t thread, const std::vector<int>& thread_of) const {
  const int h = home[task];
  return h >= 0 && thread_of[std::size_t(h)] >= 0 && std::size_t(thread_of[std::size_t(h)]) != thread ? away_cost[task] : cost[task];
}

namespace {

// Which thread runs each task of a plan (-1: none).
std::vector<int> threads_of(const std::vector<std::vector<int>>& plan, std::size_t tasks) {
  std::vector<int> thread(tasks, -1);
  for (std::size_t k = 0; k < plan.size(); ++k)
    for (int task : plan[k]) thread[std::size_t(task)] = int(k);
  return thread;
}

// A list schedule of the graph's reverse: the tasks nothing waits for are placed first, each ready
// task on the thread free soonest (in reversed time), `priority` deciding among the ready ones.
std::vector<std::vector<int>> reverse_list_schedule(const TaskGraph& graph, int threads, const std::vector<double>& priority) {
  const std::size_t n = graph.size();
  std::vector<std::vector<int>> plan(std::size_t(std::max(threads, 1)));
  std::vector<std::size_t> waiting(n, 0);  // tasks that wait for it, not yet placed
  for (std::size_t t = 0; t < n; ++t)
    for (int d : graph.after[t]) ++waiting[std::size_t(d)];
  std::vector<double> ready_at(n, 0.0), free_at(plan.size(), 0.0);
  std::vector<bool> placed(n, false);
  std::vector<int> thread_of(n, -1);
  for (std::size_t round = 0; round < n; ++round) {
    std::size_t best = n;
    for (std::size_t t = 0; t < n; ++t)
      if (!placed[t] && waiting[t] == 0 && (best == n || priority[t] > priority[best])) best = t;
    // The thread where it would end soonest (its home being placed: it waits for the task).
    std::size_t thread = 0;
    const auto end_on = [&](std::size_t k) { return std::max(free_at[k], ready_at[best]) + graph.cost_on(best, k, thread_of); };
    for (std::size_t k = 1; k < plan.size(); ++k)
      if (end_on(k) < end_on(thread)) thread = k;
    const double end = end_on(thread);
    free_at[thread] = end;
    placed[best] = true;
    thread_of[best] = int(thread);
    plan[thread].push_back(int(best));
    for (int d : graph.after[best]) {
      ready_at[std::size_t(d)] = std::max(ready_at[std::size_t(d)], end);
      --waiting[std::size_t(d)];
    }
  }
  for (auto& list : plan) std::reverse(list.begin(), list.end());
  return plan;
}

}  // namespace

namespace {

// Runs the plan by the graph's costs, each thread starting a task as soon as it and the task's inputs
// are free: each task's start, and the plan's length.
double simulate(const TaskGraph& graph, const std::vector<std::vector<int>>& plan, std::vector<double>& start) {
  std::vector<double> end(graph.size(), -1.0), free_at(plan.size(), 0.0);
  const std::vector<int> thread_of = threads_of(plan, graph.size());
  start.assign(graph.size(), 0.0);
  std::vector<std::size_t> next(plan.size(), 0);
  std::size_t done = 0;
  for (bool moved = true; moved;) {
    moved = false;
    for (std::size_t k = 0; k < plan.size(); ++k)
      for (; next[k] < plan[k].size(); ++next[k]) {
        const auto task = std::size_t(plan[k][next[k]]);
        double at = free_at[k];
        bool ready = true;
        for (int d : graph.after[task]) {
          ready = ready && end[std::size_t(d)] >= 0;
          at = std::max(at, end[std::size_t(d)]);
        }
        if (!ready) break;
        start[task] = at;
        end[task] = free_at[k] = at + graph.cost_on(task, k, thread_of);
        ++done;
        moved = true;
      }
  }
  if (done != graph.size()) throw std::logic_error("a plan whose threads wait for each other forever");
  return *std::max_element(free_at.begin(), free_at.end());
}

}  // namespace

double plan_length(const TaskGraph& graph, const std::vector<std::vector<int>>& plan) {
  std::vector<double> start;
  return simulate(graph, plan, start);
}

namespace {

// Per thread, its tasks in the order `order` gives them.
std::vector<std::vector<int>> lists_of(const std::vector<int>& order, const std::vector<int>& thread_of, std::size_t threads) {
  std::vector<std::vector<int>> plan(threads);
  for (int task : order) plan[std::size_t(thread_of[std::size_t(task)])].push_back(task);
  return plan;
}

}  // namespace

std::vector<std::vector<int>> plan_task_graph(const TaskGraph& graph, int threads) {
  const std::size_t n = graph.size(), team = std::size_t(std::max(threads, 1));
  // Two orders of the ready tasks: the largest first (the updates end the step and the small passes
  // fill the gaps that the updates' sizes leave), or the longest chain from the step's start first.
  std::vector<double> chain(n, 0.0);
  for (std::size_t t = 0; t < n; ++t) {
    for (int d : graph.after[t]) chain[t] = std::max(chain[t], chain[std::size_t(d)]);
    chain[t] += graph.cost[t];
  }
  auto plan = reverse_list_schedule(graph, threads, graph.cost);
  auto other = reverse_list_schedule(graph, threads, chain);
  if (plan_length(graph, other) < plan_length(graph, plan)) plan = std::move(other);
  if (team == 1) return plan;
  // Then, while that shortens the plan: single tasks moved to another thread or another place, and
  // pairs exchanged between threads (the list schedules place a task without knowing where its home's
  // other tasks go). Every thread keeps to one order of all the tasks (at first, by their start in
  // the plan), which keeps the plan deadlock-free.
  std::vector<double> start;
  simulate(graph, plan, start);
  std::vector<int> thread_of = threads_of(plan, n);
  std::vector<int> order(n);
  for (std::size_t t = 0; t < n; ++t) order[t] = int(t);
  // Ties by index: a task's inputs come before it (a zero-cost task starts when its input ends).
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return start[std::size_t(a)] < start[std::size_t(b)]; });
  double length = plan_length(graph, lists_of(order, thread_of, team));
  for (int pass = 0; pass < 20; ++pass) {
    bool better = false;
    const auto keep_if_shorter = [&] {
      const double moved = plan_length(graph, lists_of(order, thread_of, team));
      if (!(moved < length * (1 - 1e-12))) return false;
      length = moved;
      better = true;
      return true;
    };
    // A task to another thread or another place in the order: anywhere after what it waits for and
    // before what waits for it, so the order stays one the threads can follow.
    for (std::size_t task = 0; task < n; ++task) {
      const auto at = std::size_t(std::find(order.begin(), order.end(), int(task)) - order.begin());
      const int was_thread = thread_of[task];
      order.erase(order.begin() + std::ptrdiff_t(at));
      std::size_t lo = 0, hi = order.size();
      for (std::size_t i = 0; i < order.size(); ++i) {
        const auto other = std::size_t(order[i]);
        if (std::find(graph.after[task].begin(), graph.after[task].end(), int(other)) != graph.after[task].end()) lo = i + 1;
        if (hi == order.size() && std::find(graph.after[other].begin(), graph.after[other].end(), int(task)) != graph.after[other].end())
          hi = i;
      }
      std::size_t best_at = at;
      int best_thread = was_thread;
      for (std::size_t k = 0; k < team; ++k)
        for (std::size_t place = lo; place <= hi; ++place) {
          if (int(k) == was_thread && place == at) continue;
          order.insert(order.begin() + std::ptrdiff_t(place), int(task));
          thread_of[task] = int(k);
          if (keep_if_shorter()) best_at = place, best_thread = int(k);
          order.erase(order.begin() + std::ptrdiff_t(place));
        }
      thread_of[task] = best_thread;
      order.insert(order.begin() + std::ptrdiff_t(best_at), int(task));
    }
    // Exchanges: a move that would unbalance the threads may pay off with one back.
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        const auto a = std::size_t(order[i]), b = std::size_t(order[j]);
        if (thread_of[a] == thread_of[b]) continue;
        std::swap(thread_of[a], thread_of[b]);
        if (!keep_if_shorter()) std::swap(thread_of[a], thread_of[b]);
      }
    if (!better) break;
  }
  return lists_of(order, thread_of, team);
}

TaskStamps::TaskStamps(std::size_t tasks) : size_(tasks), stamp_(new std::atomic<std::uint32_t>[tasks]) {
  for (std::size_t t = 0; t < tasks; ++t) stamp_[t].store(0, std::memory_order_relaxed);
}

TaskStamps& TaskStamps::operator=(const TaskStamps& other) {
  if (this != &other) *this = TaskStamps(other.size_);
  return *this;
}

std::uint32_t TaskStamps::next_epoch() {
  if (++epoch_ == 0) {  // after 2^32 steps: an old stamp must not pass for the new epoch
    for (std::size_t t = 0; t < size_; ++t) stamp_[t].store(0, std::memory_order_relaxed);
    epoch_ = 1;
  }
  return epoch_;
}

void TaskStamps::finish(int task, std::uint32_t epoch) {
  // Sequentially consistent, so that notify's look for sleepers cannot pass the store.
  stamp_[std::size_t(task)].store(epoch, std::memory_order_seq_cst);
  stamp_[std::size_t(task)].notify_all();
}

void TaskStamps::await(int task, std::uint32_t epoch, bool spin) const {
  const std::atomic<std::uint32_t>& s = stamp_[std::size_t(task)];
  if (s.load(std::memory_order_acquire) == epoch) return;
  // About 0.1 to 0.5 ms of spinning, as long as libgomp's barriers spin, when each thread has a core.
  for (int i = 0; spin && i < 20000; ++i) {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#endif
    if (s.load(std::memory_order_acquire) == epoch) return;
  }
  for (std::uint32_t seen; (seen = s.load(std::memory_order_acquire)) != epoch;) s.wait(seen, std::memory_order_acquire);
}

}  // namespace gdcbf::neural
