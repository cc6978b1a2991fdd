// DSRL's online trajectory buffer (FSRL's TrajectoryBuffer as DSRL's expert script configures it): a
// finished episode is admitted only if its reward and cost returns lie in a window; when the buffer
// reaches `thin_at` x capacity episodes it is cut back to exactly `capacity` on a g x g grid over the
// buffer's current (R, C) range, g = ceil(sqrt(capacity)): first the most recent episode of every
// non-empty cell, then, until the capacity is reached, the most recent remaining episode of a cell
// drawn uniformly among the non-empty ones. The kept episodes stay in insertion order. This flattens
// the data's density on the reward-cost plane and keeps its rare regions (dsrl-data.md section 2.1).
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace gdcbf::experiments {

struct ReturnWindow {
  double reward_min = -9999, reward_max = 9999;  // DSRL's defaults; 0 for the Safety-Gymnasium tasks
  double cost_min = 0, cost_max = 300;
  bool admits(double reward, double cost) const {
    return reward >= reward_min && reward <= reward_max && cost >= cost_min && cost <= cost_max;
  }
};

// An episode as the buffer sees it: its returns and the caller's handle (for example its index in the
// logged stream).
struct EpisodeReturns {
  double reward = 0, cost = 0;
  std::uint64_t id = 0;
};

class TrajectoryBuffer {
 public:
  // Throws std::invalid_argument for a capacity of 0 or thin_at below 1.
  TrajectoryBuffer(std::size_t capacity, ReturnWindow window, double thin_at = 1.5, std::uint64_t seed = 0);

  // Admits the episode if its returns lie in the window (false otherwise), thinning when full.
  bool offer(const EpisodeReturns& episode);

  const std::vector<EpisodeReturns>& episodes() const { return episodes_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t grid_size() const { return grid_; }  // g: the grid is g x g
  std::size_t thinnings() const { return thinnings_; }

  // What a resumed run needs to go on as if never stopped: the kept episodes, the thinning's generator
  // (as text) and the count of thinnings.
  std::string generator_state() const;
  void restore(std::vector<EpisodeReturns> episodes, const std::string& generator_state, std::size_t thinnings);

 private:
  void thin();

  std::size_t capacity_, grid_;
  ReturnWindow window_;
  std::size_t trigger_;
  std::mt19937_64 rng_;
  std::vector<EpisodeReturns> episodes_;
  std::size_t thinnings_ = 0;
};

}  // namespace gdcbf::experiments
