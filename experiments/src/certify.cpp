#include "gdcbf/experiments/certify.hpp"

#include "gdcbf/core/thread_count.hpp"
#include "gdcbf/neural/interval_bounds.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/tabular/model_builder.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace gdcbf::experiments {

namespace {
// The cells' team: 0 is every core; no more than a process may start (core/thread_count.hpp).
int team_size(int threads) {
  check_thread_count(threads, "certify");
  return threads == 0 ? omp_get_num_procs() : threads;
}
}  // namespace


void CertificationDomain::observation_boxes(std::size_t cell, int split, Eigen::MatrixXd& lo, Eigen::MatrixXd& hi) const {
  const StateBox whole = cell_state_box(cell);
  const std::size_t dims = whole.lo.size();
  std::size_t count = 1;
  for (std::size_t d = 0; d < dims; ++d) count *= std::size_t(split);
  std::vector<Eigen::MatrixXd> los, his;
  Eigen::Index columns = 0;
  StateBox part = whole;
  for (std::size_t index = 0; index < count; ++index) {
    std::size_t rest = index;
    for (std::size_t d = dims; d-- > 0;) {  // axis 0 outermost
      const auto i = int(rest % std::size_t(split));
      rest /= std::size_t(split);
      // Sub-box ends from the cell's own ends, so the sub-boxes cover the cell despite rounding, then
      // widened outward by a relative 1e-15 so that rounded interior ends leave no gap.
      const double l = whole.lo[d], h = whole.hi[d];
      const double a = i == 0 ? l : l + (h - l) * i / split, b = i + 1 == split ? h : l + (h - l) * (i + 1) / split;
      part.lo[d] = a - (std::abs(a) * 1e-15 + 1e-300);
      part.hi[d] = b + (std::abs(b) * 1e-15 + 1e-300);
    }
    los.emplace_back();
    his.emplace_back();
    box_observations(part, los.back(), his.back());
    columns += los.back().cols();
  }
  lo.resize(los.front().rows(), columns);
  hi.resize(los.front().rows(), columns);
  Eigen::Index at = 0;
  for (std::size_t i = 0; i < los.size(); at += los[i].cols(), ++i) {
    lo.middleCols(at, los[i].cols()) = los[i];
    hi.middleCols(at, his[i].cols()) = his[i];
  }
}

StateBox CertificationDomain::step_box(const StateBox&, std::size_t) const {
  throw std::logic_error("certify: this domain has no multi-step successors");
}
bool CertificationDomain::box_may_violate(const StateBox&) const {
  throw std::logic_error("certify: this domain has no multi-step successors");
}
void CertificationDomain::box_cells(const StateBox&, std::vector<std::uint32_t>&, bool&) const {
  throw std::logic_error("certify: this domain has no multi-step successors");
}
CertificationDomain::Subdivision CertificationDomain::subdivided() const { return {}; }

namespace {

// Bounds of the ensemble-max Q_h(s, a) over the batch's boxes for candidate j: the max of the members'
// bounds, elementwise (max is monotone in each argument).
void candidate_bounds(const neural::EnsembleCandidateBounds& bounder, std::size_t members, std::size_t j, Eigen::VectorXd& lo,
                      Eigen::VectorXd& hi) {
  Eigen::VectorXd member_lo, member_hi;
  for (std::size_t p = 0; p < members; ++p) {
    bounder.output(p, j, member_lo, member_hi);
    if (p == 0) {
      lo = member_lo;
      hi = member_hi;
    } else {
      lo = lo.cwiseMax(member_lo);
      hi = hi.cwiseMax(member_hi);
    }
  }
}

struct CellBounds {
  bool learnt = false, claimed = false;
  std::uint32_t choosable = 0;
  std::size_t boxes = 0;
};

// Whether the float64 difference q_j - m of two float32 values can come out <= margin while the real
// difference is `d` (or come out above it): a few ulps of slack for the rounding of the subtraction,
// none at margin 0, where the comparison is exact.
bool surely_above(double d, double margin) { return d > margin + 4 * std::numeric_limits<double>::epsilon() * std::max(std::abs(d), margin); }
bool surely_within(double d, double margin) { return d + 4 * std::numeric_limits<double>::epsilon() * std::max(std::abs(d), margin) <= margin; }

// Per raw observation box, the candidates the policy can pick there (bit j); `claimed`, when given,
// says whether the smallest upper bound of the candidates' Q_h is <= 0 on every box. Candidate j is
// eligible at a point when Q_h(a_j) - Q_h(a_l) <= margin for every l, and the policy takes the first
// eligible one in `order`. So j is never picked in a box where some difference surely exceeds the
// margin, nor where a candidate before it is eligible everywhere.
std::vector<std::uint32_t> choosable_per_box(const SafetyCritic& critic, neural::EnsembleCandidateBounds& bounder, std::size_t k,
                                             const Eigen::MatrixXd& lo, const Eigen::MatrixXd& hi, neural::BoundMethod method,
                                             double margin, const std::vector<int>& order, bool* claimed, bool twin) {
  bounder.set_boxes(neural::normalized_observation_boxes(critic.normalizer, {lo, hi}));
  const Eigen::Index nb = lo.cols();
  std::vector<Eigen::VectorXd> c_lo(k), c_hi(k);
  for (std::size_t j = 0; j < k; ++j) candidate_bounds(bounder, critic.members.size(), j, c_lo[j], c_hi[j]);
  if (claimed) {
    Eigen::VectorXd min_hi = Eigen::VectorXd::Constant(nb, std::numeric_limits<double>::infinity());
    for (std::size_t j = 0; j < k; ++j) min_hi = min_hi.cwiseMin(c_hi[j]);
    *claimed = (min_hi.array() <= 0).all();
  }
  // Bounds of D_jl = Q_h(a_j) - Q_h(a_l), the tighter of two: the candidates' own intervals, and the
  // members' bounds of their differences. With an ensemble, D = max_p A_p - max_q B_q for A = Q(a_j),
  // B = Q(a_l): taking q as B's maximiser, D >= A_p - B_q for every p, so D >= min_q max_p lo(A_p - B_q);
  // taking p as A's maximiser, D <= A_p - B_q for every q, so D <= max_p min_q hi(A_p - B_q). Pairs of
  // different members count too: where the members disagree by more than the actions differ, the
  // same-member differences alone cannot separate the actions.
  std::vector<Eigen::VectorXd> d_lo(k * k), d_hi(k * k);
  Eigen::VectorXd m_lo, m_hi;
  for (std::size_t j = 0; j < k; ++j)
    for (std::size_t l = j + 1; l < k; ++l) {
      const std::size_t members = critic.members.size();
      const double inf = std::numeric_limits<double>::infinity();
      Eigen::VectorXd worst_lo = Eigen::VectorXd::Constant(nb, inf), worst_hi = Eigen::VectorXd::Constant(nb, -inf);
      std::vector<Eigen::VectorXd> best_lo(members, Eigen::VectorXd::Constant(nb, -inf)),
          least_hi(members, Eigen::VectorXd::Constant(nb, inf));  // per q: max over p; per p: min over q
      for (std::size_t p = 0; p < members; ++p)
        for (std::size_t q = 0; q < members; ++q) {
          if (twin) bounder.difference_twin(p, j, q, l, m_lo, m_hi, method);
          else bounder.difference(p, j, q, l, m_lo, m_hi, method);
          best_lo[q] = best_lo[q].cwiseMax(m_lo);
          least_hi[p] = least_hi[p].cwiseMin(m_hi);
        }
      for (std::size_t m = 0; m < members; ++m) {
        worst_lo = worst_lo.cwiseMin(best_lo[m]);
        worst_hi = worst_hi.cwiseMax(least_hi[m]);
      }
      d_lo[j * k + l] = worst_lo.cwiseMax(c_lo[j] - c_hi[l]);
      d_hi[j * k + l] = worst_hi.cwiseMin(c_hi[j] - c_lo[l]);
      d_lo[l * k + j] = -d_hi[j * k + l];
      d_hi[l * k + j] = -d_lo[j * k + l];
    }
  // NaN-proof: a comparison with NaN proves nothing, so whatever is not provably excluded counts.
  std::vector<std::uint32_t> masks(std::size_t(nb), 0);
  for (Eigen::Index b = 0; b < nb; ++b) {
    for (const int jj : order) {
      const auto j = std::size_t(jj);
      bool never = false, always = true;
      for (std::size_t l = 0; l < k; ++l) {
        if (l == j) continue;
        never = never || surely_above(d_lo[j * k + l](b), margin);
        always = always && surely_within(d_hi[j * k + l](b), margin);
      }
      if (!never) masks[std::size_t(b)] |= 1u << j;
      if (always) break;  // eligible everywhere: nothing after it in the order is ever picked
    }
  }
  return masks;
}

// Which candidates the argmin can pick in one cell, and the network's claims there.
CellBounds bound_cell(const CertificationDomain& domain, const SafetyCritic& critic, const CertifyOptions& options,
                      SafetyPolicy& point, neural::EnsembleCandidateBounds& bounder, std::size_t cell) {
  const Eigen::MatrixXf& candidates = domain.candidate_actions();
  const auto k = std::size_t(candidates.cols());
  const std::vector<int> order = choice_order(candidates);
  CellBounds r;
  Eigen::MatrixXd centre_obs, lo, hi;
  domain.claim_observations(cell, centre_obs);
  // Learnt: min over the candidates of Q_h <= 0 at every claim observation, as the network computes it.
  Eigen::VectorXd best = point.values(centre_obs, 0);
  for (std::size_t j = 1; j < k; ++j) best = best.cwiseMin(point.values(centre_obs, j));
  r.learnt = (best.array() <= 0).all();
  if (!r.learnt || !options.prove) return r;  // never certified: no bounds needed
  domain.observation_boxes(cell, options.split, lo, hi);
  r.boxes = std::size_t(lo.cols());
  std::vector<std::uint32_t> masks = choosable_per_box(critic, bounder, k, lo, hi, options.bounds, options.tie_margin, order, &r.claimed, options.twin_bounds);
  // Refinement: a box that leaves more than one candidate pickable is halved along its widest side (in
  // the network's normalised units) and both halves bounded again, up to `refine` times; the halves
  // cover the box, so the union of their masks is still sound. Settled boxes add their mask at once.
  for (int level = 0;; ++level) {
    std::vector<Eigen::Index> open;
    for (Eigen::Index b = 0; b < lo.cols(); ++b) {
      if (level < options.refine && __builtin_popcount(masks[std::size_t(b)]) > 1) open.push_back(b);
      else r.choosable |= masks[std::size_t(b)];
    }
    if (open.empty()) break;
    const auto m = Eigen::Index(open.size());
    Eigen::MatrixXd next_lo(lo.rows(), 2 * m), next_hi(lo.rows(), 2 * m);
    for (Eigen::Index i = 0; i < m; ++i) {
      const Eigen::Index b = open[std::size_t(i)];
      Eigen::Index axis = 0;
      double widest = -1;
      for (Eigen::Index d = 0; d < lo.rows(); ++d) {
        const double scale = critic.normalizer.enabled() ? double(critic.normalizer.std(d)) : 1.0;
        const double width = (hi(d, b) - lo(d, b)) / scale;
        if (width > widest) widest = width, axis = d;
      }
      const double middle = 0.5 * (lo(axis, b) + hi(axis, b));
      next_lo.col(2 * i) = next_lo.col(2 * i + 1) = lo.col(b);
      next_hi.col(2 * i) = next_hi.col(2 * i + 1) = hi.col(b);
      next_hi(axis, 2 * i) = middle;
      next_lo(axis, 2 * i + 1) = middle;
    }
    masks = choosable_per_box(critic, bounder, k, next_lo, next_hi, options.bounds, options.tie_margin, order, nullptr, options.twin_bounds);
    r.boxes += std::size_t(2 * m);
    lo = std::move(next_lo);
    hi = std::move(next_hi);
  }
  return r;
}

// The candidates the policy can pick somewhere in each of a batch of boxes: proven by bounds, or seen
// at random states (the diagnostic). `ids` seed the samples, one stream per box.
using ChoiceOracle = std::function<std::vector<std::uint32_t>(const std::vector<StateBox>& boxes, const std::vector<std::uint64_t>& ids)>;

ChoiceOracle bounded_choices(const CertificationDomain& domain, const SafetyCritic& critic, const CertifyOptions& options) {
  return [&domain, &critic, &options, order = choice_order(domain.candidate_actions())](const std::vector<StateBox>& boxes,
                                                                                      const std::vector<std::uint64_t>&) {
    std::vector<std::uint32_t> masks(boxes.size(), 0);
    constexpr std::size_t chunk = 64;  // boxes per bound call: batched matrix products
    const std::size_t chunks = (boxes.size() + chunk - 1) / chunk;
    const auto k = std::size_t(domain.candidate_actions().cols());
#pragma omp parallel num_threads(team_size(options.threads))
    {
    neural::EnsembleCandidateBounds bounder(critic.members, domain.candidate_actions().cast<double>());
#pragma omp for schedule(dynamic, 1)
    for (std::size_t c = 0; c < chunks; ++c) {
      const std::size_t first = c * chunk, last = std::min(boxes.size(), first + chunk);
      std::vector<Eigen::MatrixXd> los(last - first), his(last - first);
      Eigen::Index columns = 0;
      for (std::size_t i = first; i < last; ++i) {
        domain.box_observations(boxes[i], los[i - first], his[i - first]);
        columns += los[i - first].cols();
      }
      Eigen::MatrixXd lo(los.front().rows(), columns), hi(los.front().rows(), columns);
      std::vector<std::size_t> owner(static_cast<std::size_t>(columns));
      Eigen::Index at = 0;
      for (std::size_t i = first; i < last; ++i) {
        const Eigen::Index w = los[i - first].cols();
        lo.middleCols(at, w) = los[i - first];
        hi.middleCols(at, w) = his[i - first];
        std::fill(owner.begin() + at, owner.begin() + at + w, i);
        at += w;
      }
      const std::vector<std::uint32_t> per_column =
          choosable_per_box(critic, bounder, k, lo, hi, options.bounds, options.tie_margin, order, nullptr, options.twin_bounds);
      for (std::size_t col = 0; col < per_column.size(); ++col) masks[owner[col]] |= per_column[col];
    }
    }
    return masks;
  };
}

ChoiceOracle sampled_choices(const CertificationDomain& domain, const SafetyCritic& critic, const CertifyOptions& options) {
  return [&domain, &critic, &options](const std::vector<StateBox>& boxes, const std::vector<std::uint64_t>& ids) {
    std::vector<std::uint32_t> masks(boxes.size(), 0);
#pragma omp parallel num_threads(team_size(options.threads))
    {
      SafetyPolicy policy(critic, domain.candidate_actions(), options.samples, options.tie_margin);
      Eigen::MatrixXd observations;
      std::vector<int> actions;
#pragma omp for schedule(dynamic, 64)
      for (std::size_t i = 0; i < boxes.size(); ++i) {
        std::mt19937_64 rng(options.sample_seed * 0x9E3779B97F4A7C15ull + ids[i]);
        domain.sample_observations(boxes[i], options.samples, rng, observations);
        policy.choose(observations, actions);
        for (const int a : actions) masks[i] |= 1u << a;
      }
    }
    return masks;
  };
}

// Per cell, every cell a trajectory of the closed loop from it can be in when its excursion ends, and
// whether it can leave the grid. With horizon 1, the one-step images of every candidate the cell's mask
// holds. With more, each candidate's image box is followed, its own choices found by `oracle`, step by
// step while the boxes stay clear of the constraint and the grid's edge; an excursion ends in the cells
// of its last clear box (or, at the first step, in the exact one-step images).
struct Successors {
  std::vector<std::vector<std::uint32_t>> cells;
  std::vector<std::uint8_t> leaves;
};

Successors closed_loop_successors(const CertificationDomain& domain, const CertifyOptions& options,
                                  const std::vector<std::uint8_t>& unsafe, const std::vector<std::uint32_t>& cell_choices,
                                  const ChoiceOracle& oracle) {
  const std::size_t n = domain.cells(), k = std::size_t(domain.candidate_actions().cols());
  Successors r{std::vector<std::vector<std::uint32_t>>(n), std::vector<std::uint8_t>(n, 0)};
  const auto report = [&](std::size_t done) {
    if (options.progress && !options.progress("cells followed", done, n))
      throw CertifyInterrupted(fmt::format("interrupted after following {} of {} cells: nothing is certified", done, n));
  };
  std::vector<std::uint32_t> found;
  const auto add_cells = [&](std::size_t cell, const std::vector<std::uint32_t>& cells, bool leaves) {
    r.cells[cell].insert(r.cells[cell].end(), cells.begin(), cells.end());
    if (leaves) r.leaves[cell] = 1;
  };
  const auto end_in_box = [&](std::size_t cell, const StateBox& box) {
    bool leaves = false;
    domain.box_cells(box, found, leaves);
    add_cells(cell, found, leaves);
  };
  std::vector<std::uint32_t> owners;
  std::vector<StateBox> boxes;
  for (std::size_t cell = 0; cell < n; ++cell) {
    if (cell % 4096 == 0) report(cell);
    if (unsafe[cell]) continue;
    const StateBox start = options.horizon > 1 ? domain.cell_state_box(cell) : StateBox{};
    for (std::size_t j = 0; j < k; ++j) {
      if (!(cell_choices[cell] >> j & 1u)) continue;
      if (options.horizon > 1) {
        StateBox next = domain.step_box(start, j);
        if (!domain.box_may_violate(next)) {
          owners.push_back(std::uint32_t(cell));
          boxes.push_back(std::move(next));
          continue;
        }
      }
      bool leaves = false;
      domain.successors(cell, j, found, leaves);
      add_cells(cell, found, leaves);
    }
  }
  std::vector<std::uint32_t> followed(n);
  std::vector<std::uint64_t> ids;
  for (int step = 1; !boxes.empty(); ++step) {
    if (step == options.horizon) {
      for (std::size_t i = 0; i < boxes.size(); ++i) end_in_box(owners[i], boxes[i]);
      break;
    }
    ids.resize(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) ids[i] = (std::uint64_t(step) << 40) + i;
    const std::vector<std::uint32_t> masks = oracle(boxes, ids);
    std::fill(followed.begin(), followed.end(), 0);
    for (std::size_t i = 0; i < boxes.size(); ++i) followed[owners[i]] += std::uint32_t(__builtin_popcount(masks[i]));
    std::vector<std::uint32_t> next_owners;
    std::vector<StateBox> next_boxes, children;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const std::uint32_t cell = owners[i];
      bool clear = followed[cell] <= std::uint32_t(options.branches);
      children.clear();
      for (std::size_t j = 0; clear && j < k; ++j) {
        if (!(masks[i] >> j & 1u)) continue;
        children.push_back(domain.step_box(boxes[i], j));
        clear = !domain.box_may_violate(children.back());
      }
      if (!clear) {  // the box's states are somewhere in its cells: the excursion ends here
        end_in_box(cell, boxes[i]);
        continue;
      }
      for (StateBox& child : children) {
        next_owners.push_back(cell);
        next_boxes.push_back(std::move(child));
      }
    }
    owners = std::move(next_owners);
    boxes = std::move(next_boxes);
  }
  for (auto& cells : r.cells) {
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  }
  report(n);
  return r;
}

// The greatest set of cells that are not unsafe and whose successors all lie in it or in `known_safe`
// (an invariant set found before, empty if none): the exact engine's graph fixed point on the closed
// loop as a finite model of the cells it has to decide (one choice per cell, to all its successors),
// with two absorbing sinks: `out` (unsafe cells, leaving the grid) and `safe` (the known invariant set).
std::vector<std::uint8_t> closed_loop_invariant(const std::vector<std::uint8_t>& unsafe, const Successors& successors,
                                                const std::vector<std::uint8_t>& known_safe = {}) {
  const std::size_t n = unsafe.size();
  const auto is_known = [&](std::size_t cell) { return !known_safe.empty() && known_safe[cell]; };
  std::vector<tabular::Index> state_of(n, 0);
  tabular::Index decided = 0;
  for (std::size_t cell = 0; cell < n; ++cell)
    if (!unsafe[cell] && !is_known(cell)) state_of[cell] = decided++;
  const tabular::Index out = decided, safe = decided + 1;
  const auto target = [&](std::size_t cell) { return is_known(cell) ? safe : unsafe[cell] ? out : state_of[cell]; };
  tabular::ModelBuilder builder("certify", 0.99);
  for (std::size_t cell = 0; cell < n; ++cell) {
    if (unsafe[cell] || is_known(cell)) continue;
    builder.add_state(std::to_string(cell));
    builder.add_choice("policy", 0.0, 0.0);
    const std::vector<std::uint32_t>& next = successors.cells[cell];
    const bool leaves = successors.leaves[cell] != 0;
    if (next.empty() && !leaves) {
      builder.add_successor(state_of[cell], 1.0);
      continue;
    }
    const double share = 1.0 / double(next.size() + (leaves ? 1 : 0));
    for (const std::uint32_t s : next) builder.add_successor(target(s), share);
    if (leaves) builder.add_successor(out, share);
  }
  builder.add_state("out");
  builder.add_choice("policy", 0.0, 1.0);
  builder.add_successor(out, 1.0);
  builder.add_state("safe");
  builder.add_choice("policy", 0.0, 0.0);
  builder.add_successor(safe, 1.0);
  const tabular::ExactSafeSet fixed_point = tabular::compute_exact_safe_set(builder.finish("certify"));
  std::vector<std::uint8_t> invariant(n, 0);
  for (std::size_t cell = 0; cell < n; ++cell)
    if (!unsafe[cell] && !is_known(cell)) invariant[cell] = fixed_point.safe_state[std::size_t(state_of[cell])];
  return invariant;
}

// One grid's certificate: the bounds of the `active` cells (every cell if empty), then the greatest
// invariant set of the closed loop among them, into which the `known_safe` cells may also be entered.
struct LevelCertificate {
  std::vector<CellBounds> bounds;
  std::vector<std::uint8_t> unsafe, invariant;
};

LevelCertificate certify_level(const CertificationDomain& domain, const SafetyCritic& critic, const CertifyOptions& options,
                               const std::vector<std::uint8_t>& active, const std::vector<std::uint8_t>& known_safe,
                               const std::string& stage) {
  const Eigen::MatrixXf& candidates = domain.candidate_actions();
  const std::size_t n = domain.cells();
  const auto is_active = [&](std::size_t cell) { return active.empty() || active[cell]; };
  LevelCertificate r{std::vector<CellBounds>(n), std::vector<std::uint8_t>(n), {}};
  std::size_t total = 0;
  for (std::size_t cell = 0; cell < n; ++cell) total += is_active(cell);
  std::string failure;
  std::atomic<std::size_t> bounded{0};
  std::atomic<bool> stop{false};
  const auto report = [&](std::size_t done) {
    if (options.progress && !options.progress(stage, done, total)) stop = true;
  };
  report(0);
#pragma omp parallel num_threads(team_size(options.threads))
  {
    SafetyPolicy point(critic, candidates, 1 << 12);
    neural::EnsembleCandidateBounds bounder(critic.members, candidates.cast<double>());
    const bool reporter = omp_get_thread_num() == 0;
#pragma omp for schedule(dynamic, 16)
    for (std::size_t cell = 0; cell < n; ++cell) {
      if (!is_active(cell) || stop.load(std::memory_order_relaxed)) continue;
      try {
        r.bounds[cell] = bound_cell(domain, critic, options, point, bounder, cell);
      } catch (const std::exception& e) {
#pragma omp critical
        failure = e.what();
      }
      const std::size_t done = bounded.fetch_add(1, std::memory_order_relaxed) + 1;
      if (reporter) report(done);
    }
  }
  if (!failure.empty()) throw std::invalid_argument(failure);
  if (stop) throw CertifyInterrupted(fmt::format("interrupted after bounding {} of {} cells: nothing is certified", bounded.load(), total));
  report(total);
  // Cells the network does not claim safe (at their centre) and violating cells are unsafe. (Safety
  // rests on the invariance and on no certified cell violating; Q_h <= 0 only decides which cells may
  // be certified.) Known-safe cells are not followed: the earlier certificate holds for them.
  std::vector<std::uint8_t> skip(n);
  for (std::size_t cell = 0; cell < n; ++cell) {
    r.unsafe[cell] = !is_active(cell) ? !(known_safe.empty() ? false : known_safe[cell]) : !r.bounds[cell].learnt || domain.violates(cell);
    skip[cell] = r.unsafe[cell] || (!known_safe.empty() && known_safe[cell]);
  }
  if (!options.prove) {
    r.invariant.assign(n, 0);
    return r;
  }
  std::vector<std::uint32_t> choosable(n);
  for (std::size_t cell = 0; cell < n; ++cell) choosable[cell] = r.bounds[cell].choosable;
  r.invariant = closed_loop_invariant(r.unsafe, closed_loop_successors(domain, options, skip, choosable, bounded_choices(domain, critic, options)),
                                      known_safe);
  return r;
}

// Whether every state of box `inner` lies in box `outer` (the same layer), as the doubles say.
bool box_inside(const StateBox& inner, const StateBox& outer) {
  if (inner.layer != outer.layer) return false;
  for (std::size_t d = 0; d < inner.lo.size(); ++d)
    if (!(inner.lo[d] >= outer.lo[d] && inner.hi[d] <= outer.hi[d])) return false;
  return true;
}

// Adaptive subdivision (CertifyOptions::subdivide): the learnt cells the last certificate left open
// are split and certified again, with what is certified so far as a known invariant set. Each level's
// certified pieces keep the union invariant: a piece's successors lie in certified pieces or in the
// known set, whose own successors stay in it (proofs/certification.md, "Subdivision"). Fills the
// per-plane-cell shares, `certified` (share 1), the per-level counts and the partial pieces.
void subdivide(const CertificationDomain& domain, const SafetyCritic& critic, const CertifyOptions& options,
               const LevelCertificate& base, CellVerdicts& r) {
  const std::size_t planes = domain.plane_cells();
  const CertificationDomain* coarse = &domain;
  CertificationDomain::Subdivision finest;  // owns the current level's domain once there is one
  std::vector<std::uint8_t> safe = base.invariant, open(base.invariant.size());
  std::vector<std::uint32_t> to_base(base.invariant.size());
  for (std::size_t cell = 0; cell < open.size(); ++cell) {
    open[cell] = base.bounds[cell].learnt && !base.invariant[cell];
    to_base[cell] = std::uint32_t(domain.plane_cell(cell));
  }
  const auto plane_safe = [](const CertificationDomain& d, const std::vector<std::uint8_t>& cells) {
    std::vector<std::uint8_t> plane(d.plane_cells(), 1);
    for (std::size_t cell = 0; cell < cells.size(); ++cell) plane[d.plane_cell(cell)] &= cells[cell];
    return plane;
  };
  std::vector<std::uint8_t> coarse_plane = plane_safe(domain, safe);
  for (int level = 1; level <= options.subdivide; ++level) {
    CertificationDomain::Subdivision sub = coarse->subdivided();
    if (!sub.domain) throw std::invalid_argument("certify: this task's domain cannot be subdivided");
    const CertificationDomain& fine = *sub.domain;
    const std::size_t n = fine.cells();
    std::vector<std::uint8_t> known(n, 0), active(n, 0);
    std::vector<std::uint32_t> fine_to_base(n);
    CellVerdicts::Subdivided stats;
    for (std::size_t cell = 0; cell < n; ++cell) {
      const std::uint32_t parent = sub.parent[cell];
      fine_to_base[cell] = to_base[parent];
      // A piece belongs to the known invariant set only where the doubles show it inside its parent.
      if (safe[parent] && box_inside(fine.cell_state_box(cell), coarse->cell_state_box(parent))) known[cell] = 1;
      else active[cell] = open[parent] || safe[parent];  // a piece the rounding leaves outside: its own proof
      stats.bounded_cells += active[cell];
    }
    const LevelCertificate level_certificate =
        certify_level(fine, critic, options, active, known, fmt::format("cells bounded (subdivision {})", level));
    std::vector<std::uint8_t> next_safe(n), next_open(n);
    for (std::size_t cell = 0; cell < n; ++cell) {
      next_safe[cell] = known[cell] || level_certificate.invariant[cell];
      next_open[cell] = active[cell] && level_certificate.bounds[cell].learnt && !level_certificate.invariant[cell];
    }
    const std::vector<std::uint8_t> fine_plane = plane_safe(fine, next_safe);
    for (std::size_t p = 0; p < fine.plane_cells(); ++p)
      if (fine_plane[p] && !coarse_plane[coarse->plane_cell(sub.parent[p])]) {
        ++stats.certified_pieces;
        stats.certified_outside_exact += fine.has_truth() && !fine.exact_safe(p);
      }
    r.subdivisions.push_back(stats);
    safe = std::move(next_safe);
    open = std::move(next_open);
    to_base = std::move(fine_to_base);
    coarse_plane = fine_plane;
    finest = std::move(sub);
    coarse = finest.domain.get();
  }
  // Shares from the finest level: each plane cell there is one of 4^levels equal pieces of its base cell.
  r.certified_share.assign(planes, 0);
  const double piece = 1.0 / double(coarse->plane_cells() / planes);
  for (std::size_t p = 0; p < coarse->plane_cells(); ++p)
    if (coarse_plane[p]) r.certified_share[to_base[p]] += piece;
  r.certified_share_cells = 0;
  for (std::size_t p = 0; p < planes; ++p) {
    r.certified_share[p] = std::min(1.0, r.certified_share[p]);
    if (options.subdivide > 0) r.certified[p] = r.certified_share[p] >= 1 - 1e-9;
    r.certified_share_cells += r.certified_share[p];
  }
  if (options.subdivide == 0) return;
  if (coarse->has_truth() && coarse->truth_depends_on_grid()) {
    r.finest_exact.assign(planes, 1);
    for (std::size_t p = 0; p < coarse->plane_cells(); ++p) r.finest_exact[to_base[p]] &= std::uint8_t(coarse->exact_safe(p));
  }
  std::vector<double> lo, hi;
  for (std::size_t p = 0; p < coarse->plane_cells(); ++p)
    if (coarse_plane[p] && !r.certified[to_base[p]]) {
      coarse->cell_box(p, lo, hi);
      r.piece_lo.push_back(lo);
      r.piece_hi.push_back(hi);
    }
}

}  // namespace

CellVerdicts certify(const CertificationDomain& domain, const SafetyCritic& critic, const CertifyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Eigen::MatrixXf& candidates = domain.candidate_actions();
  const auto k = std::size_t(candidates.cols());
  if (k == 0 || k > 32) throw std::invalid_argument(fmt::format("certify: {} candidate actions (1 to 32)", k));
  if (critic.members.empty()) throw std::invalid_argument("certify: the safety critic has no members");
  if (options.split < 1) throw std::invalid_argument("certify: split must be at least 1");
  if (options.samples < 0 || options.samples > (1 << 16)) throw std::invalid_argument("certify: samples must be 0 to 65536");
  if (!options.prove && options.samples == 0) throw std::invalid_argument("certify: without the proof, only the sampled diagnostic is left: give samples");
  if (!(options.tie_margin >= 0) || !std::isfinite(options.tie_margin))
    throw std::invalid_argument(fmt::format("certify: the tie margin must be a finite number >= 0, not {}", options.tie_margin));
  if (options.horizon < 1 || options.branches < 1) throw std::invalid_argument("certify: horizon and branches must be at least 1");
  if (options.horizon > 1 && !domain.steps_boxes())
    throw std::invalid_argument("certify: this task's domain has no multi-step successors (horizon 1 only)");
  // The networks' checks, once, before any parallel region: each thread then builds its own bounder.
  (void)neural::EnsembleCandidateBounds(critic.members, candidates.cast<double>());
  if (options.subdivide < 0 || options.subdivide > 8) throw std::invalid_argument("certify: subdivide must be 0 to 8");
  const std::size_t n = domain.cells();
  const LevelCertificate base = certify_level(domain, critic, options, {}, {}, "cells bounded");
  const std::vector<CellBounds>& bounds = base.bounds;
  const std::vector<std::uint8_t>& unsafe = base.unsafe;
  const std::vector<std::uint8_t>& invariant = base.invariant;

  // Per plane cell: a flag holds when it holds over every domain cell above it.
  CellVerdicts r;
  const std::size_t planes = domain.plane_cells();
  r.cell_certified = invariant;
  r.learnt.assign(planes, 1);
  r.claimed.assign(planes, 1);
  r.certified.assign(planes, 1);
  std::vector<std::uint32_t> plane_choosable(planes, 0);
  for (std::size_t cell = 0; cell < n; ++cell) {
    const std::size_t p = domain.plane_cell(cell);
    r.learnt[p] &= std::uint8_t(bounds[cell].learnt);
    r.claimed[p] &= std::uint8_t(bounds[cell].claimed);
    r.certified[p] &= r.cell_certified[cell];
    plane_choosable[p] |= bounds[cell].choosable;
    r.boxes += bounds[cell].boxes;
  }
  subdivide(domain, critic, options, base, r);
  r.exact.assign(planes, 0);
  r.doomed.assign(planes, 0);
  r.choosable_count.assign(k + 1, 0);
  for (std::size_t p = 0; p < planes; ++p) {
    r.exact[p] = r.finest_exact.empty() ? domain.exact_safe(p) : r.finest_exact[p];
    r.doomed[p] = domain.certainly_doomed(p);
    r.learnt_cells += r.learnt[p];
    r.claimed_cells += r.claimed[p];
    r.certified_cells += r.certified[p];
    r.exact_cells += r.exact[p];
    r.learnt_doomed += r.learnt[p] && r.doomed[p];
    r.learnt_uncertified += r.learnt[p] && !r.certified[p] && !r.doomed[p];
    r.certified_outside_exact += r.certified[p] && !r.exact[p];
    if (r.learnt[p]) ++r.choosable_count[std::size_t(__builtin_popcount(plane_choosable[p]))];
  }
  if (options.samples > 0) {
    const ChoiceOracle oracle = sampled_choices(domain, critic, options);
    std::vector<StateBox> cell_boxes;
    std::vector<std::uint64_t> ids;
    for (std::size_t cell = 0; cell < n; ++cell)
      if (!unsafe[cell]) cell_boxes.push_back(domain.cell_state_box(cell)), ids.push_back(cell);
    const std::vector<std::uint32_t> seen = oracle(cell_boxes, ids);
    std::vector<std::uint32_t> sampled(n, 0);
    for (std::size_t i = 0; i < ids.size(); ++i) sampled[ids[i]] = seen[i];
    const std::vector<std::uint8_t> sampled_invariant =
        closed_loop_invariant(unsafe, closed_loop_successors(domain, options, unsafe, sampled, oracle));
    r.sampled_invariant.assign(planes, 1);
    std::vector<std::uint32_t> plane_sampled(planes, 0);
    for (std::size_t cell = 0; cell < n; ++cell) {
      r.sampled_invariant[domain.plane_cell(cell)] &= sampled_invariant[cell];
      plane_sampled[domain.plane_cell(cell)] |= sampled[cell];
    }
    r.sampled_choice_count.assign(k + 1, 0);
    for (std::size_t p = 0; p < planes; ++p) {
      r.sampled_invariant_cells += r.sampled_invariant[p];
      if (r.learnt[p]) ++r.sampled_choice_count[std::size_t(__builtin_popcount(plane_sampled[p]))];
    }
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::vector<int> choice_order(const Eigen::MatrixXf& candidates) {
  std::vector<int> order(std::size_t(candidates.cols()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return candidates.col(a).norm() < candidates.col(b).norm(); });
  return order;
}

SafetyPolicy::SafetyPolicy(const SafetyCritic& critic, const Eigen::MatrixXf& candidates, int max_batch, double tie_margin)
    : normalizer_(critic.normalizer), candidates_(candidates), order_(choice_order(candidates)), tie_margin_(tie_margin) {
  for (const auto* m : critic.members) {
    neural::Mlp<float> copy(m->shape(), max_batch);
    copy.parameters() = m->parameters();
    members_.push_back(std::move(copy));
  }
}

Eigen::VectorXd SafetyPolicy::values(const Eigen::MatrixXd& observations, std::size_t candidate) {
  const Eigen::Index obs = observations.rows(), n = observations.cols(), act = candidates_.rows();
  sa_.resize(obs + act, n);
  sa_.topRows(obs) = observations.cast<float>();
  normalizer_.apply(sa_.topRows(obs));
  sa_.bottomRows(act) = candidates_.col(Eigen::Index(candidate)).replicate(1, n);
  Eigen::VectorXf q;
  for (std::size_t m = 0; m < members_.size(); ++m) {
    const Eigen::VectorXf out = members_[m].forward(sa_).row(0).transpose();
    q = m == 0 ? out : Eigen::VectorXf(q.cwiseMax(out));
  }
  return q.cast<double>();
}

void SafetyPolicy::choose(const Eigen::MatrixXd& observations, std::vector<int>& actions) {
  const Eigen::Index n = observations.cols();
  const auto k = std::size_t(candidates_.cols());
  std::vector<Eigen::VectorXd> q(k);
  Eigen::VectorXd smallest = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  for (std::size_t j = 0; j < k; ++j) {
    q[j] = values(observations, j);
    smallest = smallest.cwiseMin(q[j]);
  }
  actions.assign(std::size_t(n), order_.front());
  for (Eigen::Index i = 0; i < n; ++i)
    for (const int j : order_)
      if (q[std::size_t(j)](i) - smallest(i) <= tie_margin_) {  // exact at margin 0: equal to the minimum
        actions[std::size_t(i)] = j;
        break;
      }
}

}  // namespace gdcbf::experiments
