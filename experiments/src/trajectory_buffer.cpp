#include "gdcbf/experiments/trajectory_buffer.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace gdcbf::experiments {

TrajectoryBuffer::TrajectoryBuffer(std::size_t capacity, ReturnWindow window, double thin_at, std::uint64_t seed)
    : capacity_(capacity), grid_(std::size_t(std::ceil(std::sqrt(double(capacity))))), window_(window), rng_(seed) {
  if (capacity == 0) throw std::invalid_argument("trajectory buffer: capacity 0");
  if (!(thin_at >= 1)) throw std::invalid_argument("trajectory buffer: thinning below the capacity");
  trigger_ = std::max(capacity + 1, std::size_t(std::ceil(thin_at * double(capacity))));
}

bool TrajectoryBuffer::offer(const EpisodeReturns& episode) {
  if (!window_.admits(episode.reward, episode.cost)) return false;
  episodes_.push_back(episode);
  if (episodes_.size() >= trigger_) thin();
  return true;
}

std::string TrajectoryBuffer::generator_state() const {
  std::ostringstream out;
  out << rng_;
  return out.str();
}

void TrajectoryBuffer::restore(std::vector<EpisodeReturns> episodes, const std::string& generator_state, std::size_t thinnings) {
  if (episodes.size() >= trigger_)
    throw std::invalid_argument("trajectory buffer: a restored state holds more episodes than the buffer keeps");
  std::istringstream in(generator_state);
  in >> rng_;
  if (!in) throw std::invalid_argument("trajectory buffer: a restored generator state does not parse");
  episodes_ = std::move(episodes);
  thinnings_ = thinnings;
}

void TrajectoryBuffer::thin() {
  // The grid spans the buffer's current ranges; a degenerate range puts everything in its first cell.
  double r_lo = episodes_.front().reward, r_hi = r_lo, c_lo = episodes_.front().cost, c_hi = c_lo;
  for (const EpisodeReturns& e : episodes_) {
    r_lo = std::min(r_lo, e.reward), r_hi = std::max(r_hi, e.reward);
    c_lo = std::min(c_lo, e.cost), c_hi = std::max(c_hi, e.cost);
  }
  const auto cell_of = [&](double x, double lo, double hi) {
    if (hi <= lo) return std::size_t(0);
    return std::min(grid_ - 1, std::size_t(std::floor((x - lo) / ((hi - lo) / double(grid_)))));
  };
  // Each cell's episodes, most recent last.
  std::map<std::size_t, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < episodes_.size(); ++i)
    cells[cell_of(episodes_[i].reward, r_lo, r_hi) * grid_ + cell_of(episodes_[i].cost, c_lo, c_hi)].push_back(i);
  std::vector<bool> keep(episodes_.size(), false);
  std::size_t kept = 0;
  std::vector<std::vector<std::size_t>*> open;
  for (auto& [cell, members] : cells) {
    keep[members.back()] = true;
    members.pop_back();
    ++kept;
    if (!members.empty()) open.push_back(&members);
  }
  while (kept < capacity_ && !open.empty()) {
    const std::size_t pick = std::uniform_int_distribution<std::size_t>(0, open.size() - 1)(rng_);
    std::vector<std::size_t>& members = *open[pick];
    keep[members.back()] = true;
    members.pop_back();
    ++kept;
    if (members.empty()) open.erase(open.begin() + std::ptrdiff_t(pick));
  }
  std::vector<EpisodeReturns> out;
  out.reserve(capacity_);
  for (std::size_t i = 0; i < episodes_.size(); ++i)
    if (keep[i]) out.push_back(episodes_[i]);
  episodes_ = std::move(out);
  ++thinnings_;
}

}  // namespace gdcbf::experiments
