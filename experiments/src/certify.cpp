#include "gdcbf/experiments/certify.hpp"

#include "gdcbf/neural/interval_bounds.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/tabular/model_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <limits>
#include <stdexcept>

namespace gdcbf::experiments {

namespace {

// Bounds of the ensemble-max Q_h(s, a) over the observation boxes for one candidate a: the max of the
// members' bounds, elementwise (max is monotone in each argument).
void candidate_bounds(const SafetyCritic& critic, const neural::InputBoxes& observations, const Eigen::VectorXf& action,
                      neural::BoundMethod method, Eigen::VectorXd& lo, Eigen::VectorXd& hi) {
  const neural::InputBoxes sa = neural::with_action(observations, action.cast<double>());
  Eigen::VectorXd member_lo, member_hi;
  for (std::size_t k = 0; k < critic.members.size(); ++k) {
    neural::output_bounds(*critic.members[k], sa, member_lo, member_hi, method);
    if (k == 0) {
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

// Per raw observation box, the candidates the argmin can pick there (bit j); `claimed`, when given,
// says whether the smallest upper bound of the candidates' Q_h is <= 0 on every box.
std::vector<std::uint32_t> choosable_per_box(const SafetyCritic& critic, const Eigen::MatrixXf& candidates,
                                             const Eigen::MatrixXd& lo, const Eigen::MatrixXd& hi, neural::BoundMethod method,
                                             bool* claimed) {
  const auto k = std::size_t(candidates.cols());
  const neural::InputBoxes boxes = neural::normalized_observation_boxes(critic.normalizer, {lo, hi});
  const Eigen::Index nb = lo.cols();
  std::vector<Eigen::VectorXd> c_lo(k), c_hi(k);
  for (std::size_t j = 0; j < k; ++j)
    candidate_bounds(critic, boxes, candidates.col(Eigen::Index(j)), neural::BoundMethod::interval, c_lo[j], c_hi[j]);
  Eigen::VectorXd min_hi = Eigen::VectorXd::Constant(nb, std::numeric_limits<double>::infinity());
  for (std::size_t j = 0; j < k; ++j) min_hi = min_hi.cwiseMin(c_hi[j]);
  if (claimed) *claimed = (min_hi.array() <= 0).all();
  // Candidate j is never the argmin in a box if Q_h(s, a_j) - Q_h(s, a_l) > 0 there for some l; with
  // ensembles, max_m Q_m(a_j) - max_m Q_m(a_l) >= min_m (Q_m(a_j) - Q_m(a_l)), so the members' smallest
  // lower bound of the difference decides. Also dominated: an interval lower bound above the smallest
  // interval upper bound.
  std::vector<Eigen::VectorXd> dominated(k, Eigen::VectorXd::Zero(nb));
  for (std::size_t j = 0; j < k; ++j)
    for (Eigen::Index b = 0; b < nb; ++b)
      if (c_lo[j](b) > min_hi(b)) dominated[j](b) = 1;
  Eigen::VectorXd d_lo, d_hi, worst_lo, worst_hi;
  for (std::size_t j = 0; j < k; ++j)
    for (std::size_t l = j + 1; l < k; ++l) {
      worst_lo = Eigen::VectorXd::Constant(nb, std::numeric_limits<double>::infinity());
      worst_hi = Eigen::VectorXd::Constant(nb, -std::numeric_limits<double>::infinity());
      for (const auto* member : critic.members) {
        neural::difference_bounds(*member, boxes, candidates.col(Eigen::Index(j)).cast<double>(),
                                  candidates.col(Eigen::Index(l)).cast<double>(), d_lo, d_hi, method);
        worst_lo = worst_lo.cwiseMin(d_lo);  // of Q(a_j) - Q(a_l)
        worst_hi = worst_hi.cwiseMax(d_hi);  // so Q(a_l) - Q(a_j) >= -worst_hi
      }
      for (Eigen::Index b = 0; b < nb; ++b) {
        if (worst_lo(b) > 0) dominated[j](b) = 1;
        if (-worst_hi(b) > 0) dominated[l](b) = 1;
      }
    }
  // NaN-proof: whatever is not provably dominated counts as choosable.
  std::vector<std::uint32_t> masks(std::size_t(nb), 0);
  for (std::size_t j = 0; j < k; ++j)
    for (Eigen::Index b = 0; b < nb; ++b)
      if (!(dominated[j](b) > 0)) masks[std::size_t(b)] |= 1u << j;
  return masks;
}

// Which candidates the argmin can pick in one cell, and the network's claims there.
CellBounds bound_cell(const CertificationDomain& domain, const SafetyCritic& critic, const CertifyOptions& options,
                      SafetyPolicy& point, std::size_t cell) {
  const Eigen::MatrixXf& candidates = domain.candidate_actions();
  const auto k = std::size_t(candidates.cols());
  CellBounds r;
  Eigen::MatrixXd centre_obs, lo, hi;
  domain.claim_observations(cell, centre_obs);
  // Learnt: min over the candidates of Q_h <= 0 at every claim observation, as the network computes it.
  Eigen::VectorXd best = point.values(centre_obs, 0);
  for (std::size_t j = 1; j < k; ++j) best = best.cwiseMin(point.values(centre_obs, j));
  r.learnt = (best.array() <= 0).all();
  if (!r.learnt) return r;  // never certified: no bounds needed
  domain.observation_boxes(cell, options.split, lo, hi);
  r.boxes = std::size_t(lo.cols());
  std::vector<std::uint32_t> masks = choosable_per_box(critic, candidates, lo, hi, options.bounds, &r.claimed);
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
    masks = choosable_per_box(critic, candidates, next_lo, next_hi, options.bounds, nullptr);
    r.boxes += std::size_t(2 * m);
    lo = std::move(next_lo);
    hi = std::move(next_hi);
  }
  return r;
}

}  // namespace

CellVerdicts certify(const CertificationDomain& domain, const SafetyCritic& critic, const CertifyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Eigen::MatrixXf& candidates = domain.candidate_actions();
  const auto k = std::size_t(candidates.cols());
  if (k == 0 || k > 32) throw std::invalid_argument(fmt::format("certify: {} candidate actions (1 to 32)", k));
  if (critic.members.empty()) throw std::invalid_argument("certify: the safety critic has no members");
  if (options.split < 1) throw std::invalid_argument("certify: split must be at least 1");
  const std::size_t n = domain.cells();
  std::vector<CellBounds> bounds(n);
  std::string failure;
#pragma omp parallel num_threads(std::max(1, options.threads))
  {
    SafetyPolicy point(critic, candidates, 1 << 12);
#pragma omp for schedule(dynamic, 16)
    for (std::size_t cell = 0; cell < n; ++cell) {
      try {
        bounds[cell] = bound_cell(domain, critic, options, point, cell);
      } catch (const std::exception& e) {
#pragma omp critical
        failure = e.what();
      }
    }
  }
  if (!failure.empty()) throw std::invalid_argument(failure);

  // The closed loop as a finite model: one choice per cell to every successor of every choosable
  // candidate; cells the network does not claim safe (at their centre), violating cells and `out` are
  // unsafe. Its greatest invariant safe set is the certified set. (Safety rests on the invariance and on
  // no certified cell violating; Q_h <= 0 only decides which cells may be certified.)
  tabular::ModelBuilder builder("certify", 0.99);
  std::vector<std::uint32_t> successors, all;
  for (std::size_t cell = 0; cell < n; ++cell) {
    builder.add_state(std::to_string(cell));
    const bool unsafe = !bounds[cell].learnt || domain.violates(cell);
    all.clear();
    bool leaves = false;
    if (!unsafe)
      for (std::size_t j = 0; j < k; ++j) {
        if (!(bounds[cell].choosable >> j & 1u)) continue;
        bool l = false;
        domain.successors(cell, j, successors, l);
        leaves = leaves || l;
        all.insert(all.end(), successors.begin(), successors.end());
      }
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    builder.add_choice("policy", 0.0, unsafe ? 1.0 : 0.0);
    if (unsafe || (all.empty() && !leaves)) {
      builder.add_successor(tabular::Index(unsafe ? n : cell), 1.0);
      continue;
    }
    const double share = 1.0 / double(all.size() + (leaves ? 1 : 0));
    for (const std::uint32_t s : all) builder.add_successor(s, share);
    if (leaves) builder.add_successor(tabular::Index(n), share);
  }
  builder.add_state("out");
  builder.add_choice("policy", 0.0, 1.0);
  builder.add_successor(tabular::Index(n), 1.0);
  const tabular::ExactSafeSet fixed_point = tabular::compute_exact_safe_set(builder.finish("certify"));

  // Per plane cell: a flag holds when it holds over every domain cell above it.
  CellVerdicts r;
  const std::size_t planes = domain.plane_cells();
  r.cell_certified.assign(fixed_point.safe_state.begin(), fixed_point.safe_state.begin() + std::ptrdiff_t(n));
  r.learnt.assign(planes, 1);
  r.claimed.assign(planes, 1);
  r.certified.assign(planes, 1);
  std::vector<std::uint32_t> choosable(planes, 0);
  for (std::size_t cell = 0; cell < n; ++cell) {
    const std::size_t p = domain.plane_cell(cell);
    r.learnt[p] &= std::uint8_t(bounds[cell].learnt);
    r.claimed[p] &= std::uint8_t(bounds[cell].claimed);
    r.certified[p] &= r.cell_certified[cell];
    choosable[p] |= bounds[cell].choosable;
    r.boxes += bounds[cell].boxes;
  }
  r.exact.assign(planes, 0);
  r.doomed.assign(planes, 0);
  r.choosable_count.assign(k + 1, 0);
  for (std::size_t p = 0; p < planes; ++p) {
    r.exact[p] = domain.exact_safe(p);
    r.doomed[p] = domain.certainly_doomed(p);
    r.learnt_cells += r.learnt[p];
    r.claimed_cells += r.claimed[p];
    r.certified_cells += r.certified[p];
    r.exact_cells += r.exact[p];
    r.learnt_doomed += r.learnt[p] && r.doomed[p];
    r.learnt_uncertified += r.learnt[p] && !r.certified[p] && !r.doomed[p];
    r.certified_outside_exact += r.certified[p] && !r.exact[p];
    if (r.learnt[p]) ++r.choosable_count[std::size_t(__builtin_popcount(choosable[p]))];
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

SafetyPolicy::SafetyPolicy(const SafetyCritic& critic, const Eigen::MatrixXf& candidates, int max_batch)
    : normalizer_(critic.normalizer), candidates_(candidates) {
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
  actions.assign(std::size_t(n), 0);
  Eigen::VectorXd best;
  for (Eigen::Index j = 0; j < candidates_.cols(); ++j) {
    const Eigen::VectorXd q = values(observations, std::size_t(j));
    if (j == 0) {
      best = q;
      continue;
    }
    for (Eigen::Index i = 0; i < n; ++i)
      if (q(i) < best(i)) best(i) = q(i), actions[std::size_t(i)] = int(j);
  }
}

}  // namespace gdcbf::experiments
