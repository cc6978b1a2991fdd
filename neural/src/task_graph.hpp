// The tasks of one training step as a graph (each task runs after the tasks it reads from), which
// thread runs which task and in what order, and the stamps by which a thread waits for another's task.
// Tasks write disjoint state, so the plan decides only the speed, never the numbers.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace gdcbf::neural {

struct TaskGraph {
  std::vector<double> cost;              // estimated, in any one unit
  std::vector<std::vector<int>> after;   // per task: the tasks it waits for (added earlier)
  // A task whose data another task (its home, one that waits for it) writes or reads in bulk costs
  // more on any other thread: the data cross between the cores' caches.
  std::vector<int> home;                 // -1: none
  std::vector<double> away_cost;         // infinite: the task runs on its home's thread

  int add(double task_cost, std::vector<int> waits_for);
  // Its home: a task added later that waits for it (before the plan is made).
  void set_home(int task, int home_task, double cost_away_from_home);
  double cost_on(std::size_t task, std::size_t thread, const std::vector<int>& thread_of) const;
  std::size_t size() const { return cost.size(); }
};

// Per thread, its tasks in the order it runs them: list schedules of the reversed graph (the tasks
// that nothing waits for placed first, each on the thread free soonest), run backwards, so that a
// step ends with its largest tasks, the updates, and its many small forward passes fill the gaps the
// updates' sizes leave between the threads. Every thread's order follows one topological order of
// the graph, so waiting for a task never deadlocks.
std::vector<std::vector<int>> plan_task_graph(const TaskGraph& graph, int threads);
// The plan's length by the graph's costs, each thread starting a task as soon as it and the task's
// inputs are free; throws std::logic_error for a plan whose threads would wait for each other forever.
double plan_length(const TaskGraph& graph, const std::vector<std::vector<int>>& plan);

// Stamps[t] == epoch once task t of the current step is done; a new step takes a new epoch, so
// nothing is reset between steps. Threads that wait spin for a while (a task's partner is usually
// microseconds away), then sleep on the stamp (C++20 atomic wait).
class TaskStamps {
 public:
  TaskStamps() = default;
  explicit TaskStamps(std::size_t tasks);
  TaskStamps(const TaskStamps& other) : TaskStamps(other.size_) {}
  TaskStamps& operator=(const TaskStamps& other);
  TaskStamps(TaskStamps&&) noexcept = default;
  TaskStamps& operator=(TaskStamps&&) noexcept = default;

  // The next step's epoch; called by one thread between steps.
  std::uint32_t next_epoch();
  void finish(int task, std::uint32_t epoch);
  void await(int task, std::uint32_t epoch, bool spin) const;
  std::size_t size() const { return size_; }

 private:
  std::size_t size_ = 0;
  std::unique_ptr<std::atomic<std::uint32_t>[]> stamp_;
  std::uint32_t epoch_ = 0;
};

}  // namespace gdcbf::neural
