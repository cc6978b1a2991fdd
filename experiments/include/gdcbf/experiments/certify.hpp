// gdcbf certify: where a learnt barrier's safety policy provably keeps the system safe for ever.
//
// The safety policy is pi(s) = argmin over a finite set of candidate actions of Q_h(s, a) (the ensemble's
// max, in float32, as the trained run computes it), or, with a tie margin delta, the first candidate in
// order of effort (smallest |a| first) whose Q_h is within delta of that minimum: a policy that does
// not chatter between actions the barrier rates alike. On a grid of cells covering part of the state
// space, a task's CertificationDomain gives the sound one-step successors of every (cell, action), the
// cells that violate the constraint, and boxes covering every observation a cell's states can produce
// (the physical state and what the observation holds beside it, such as a moving target). Interval
// bounds of Q_h over those boxes (neural/interval_bounds.hpp) tell which candidates the argmin can pick
// somewhere in the cell (and whether the network claims the whole cell safe). The closed loop is then a
// finite model whose one choice per cell goes to every successor of every candidate the policy can
// pick: the exact engine's graph fixed point on it is the greatest set of learnt-safe cells (the
// network's claim at the centre) that no choice of the policy and no successor can leave. With a
// horizon above 1, a cell's successors are where multi-step excursions of boxes of states end, which
// regrids once per excursion instead of once per step. Every state of a certified cell stays safe under
// the policy for ever (proofs/certification.md).
#pragma once

#include "gdcbf/neural/dataset.hpp"
#include "gdcbf/neural/interval_bounds.hpp"
#include "gdcbf/neural/mlp.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace gdcbf::experiments {

// A box of physical states in one layer of the domain's cells (the layer is the target's phase bin,
// for tasks that track one; 0 otherwise): the cells of layer L are plane cells + L * plane_cells().
// Multi-step successors follow such boxes from step to step and only map them back to cells at the end.
struct StateBox {
  std::vector<double> lo, hi;
  std::size_t layer = 0;
};

// What the certifier needs of a task: cells, candidate actions, successors, violations, and the
// observation boxes of a cell, optionally with the task's known truth for comparison.
class CertificationDomain {
 public:
  virtual ~CertificationDomain() = default;
  virtual std::size_t cells() const = 0;
  // The candidate actions (columns, in the network's action coordinates).
  virtual const Eigen::MatrixXf& candidate_actions() const = 0;
  // Every cell the real system can reach in one step from a state of `cell` under candidate `action`,
  // ascending, and whether it can leave the grid.
  virtual void successors(std::size_t cell, std::size_t action, std::vector<std::uint32_t>& out, bool& leaves) const = 0;
  // Some state of the (closed) cell violates the constraint.
  virtual bool violates(std::size_t cell) const = 0;
  // The cell as a box of states.
  virtual StateBox cell_state_box(std::size_t cell) const = 0;
  // Raw observation boxes (one per column) whose union holds every observation a state of the box can
  // produce.
  virtual void box_observations(const StateBox& box, Eigen::MatrixXd& lo, Eigen::MatrixXd& hi) const = 0;
  // The same for a cell, each physical axis of the cell split `split` ways.
  void observation_boxes(std::size_t cell, int split, Eigen::MatrixXd& lo, Eigen::MatrixXd& hi) const;
  // Observations at the cell's centre at which the network's own claim is read (the learnt set).
  virtual void claim_observations(std::size_t cell, Eigen::MatrixXd& observations) const = 0;
  // `count` observations of random states of the box (one per column), drawn from `rng`: for the
  // sampled diagnostic only, never for a proof.
  virtual void sample_observations(const StateBox& box, int count, std::mt19937_64& rng, Eigen::MatrixXd& observations) const = 0;
  // Multi-step successors (CertifyOptions::horizon > 1) need the three calls below; a domain that has
  // them says so here.
  virtual bool steps_boxes() const { return false; }
  // A box (in the next layer) holding every state that one step of candidate `action` reaches from a
  // state of `box`.
  virtual StateBox step_box(const StateBox& box, std::size_t action) const;
  // Some state of the box may violate the constraint or lie outside the grid.
  virtual bool box_may_violate(const StateBox& box) const;
  // Every cell of the box's layer that holds a state of the box, ascending, and whether part of the box
  // lies outside the grid.
  virtual void box_cells(const StateBox& box, std::vector<std::uint32_t>& out, bool& leaves) const;
  // Cells may carry more than the plane of the picture (the target's phase, say): verdicts are reported
  // per plane cell, which holds when it holds for every cell over it.
  virtual std::size_t plane_cells() const { return cells(); }
  // Layers of a time-varying part over the plane (a target's phase bins); 1 where there is none.
  virtual int phase_bins() const { return 1; }
  virtual std::size_t plane_cell(std::size_t cell) const { return cell; }
  // A plane cell's box in state coordinates: lo and hi per axis.
  virtual void cell_box(std::size_t plane_cell, std::vector<double>& lo, std::vector<double>& hi) const = 0;
  virtual std::vector<std::string> axis_names() const = 0;
  // Known truth where the task has it, per plane cell: its centre inside the largest safe set; every state
  // of it certainly unable to stay safe.
  virtual bool exact_safe(std::size_t) const { return false; }
  virtual bool certainly_doomed(std::size_t) const { return false; }
  virtual bool has_truth() const { return false; }
  // Whether the truth is itself a grid's (an inner approximation that a finer grid enlarges, as the
  // exact engine's set for DubinsCar) rather than the system's (DoubleIntegrator's closed form). With
  // subdivision, such a truth is then read on the finest level: a cell is exact where all its pieces are.
  virtual bool truth_depends_on_grid() const { return false; }
  // For CertifyOptions::subdivide: the same domain with every plane cell split in two along each plane
  // axis (layers unchanged), and each of its cells' parent cell here. A domain without it returns an
  // empty domain pointer.
  struct Subdivision;
  virtual Subdivision subdivided() const;
};

struct CertificationDomain::Subdivision {
  std::unique_ptr<CertificationDomain> domain;
  std::vector<std::uint32_t> parent;  // per cell of `domain`
};

// The safety critic as trained: ensemble members (the policy takes their max) and the normaliser.
struct SafetyCritic {
  std::vector<const neural::Mlp<float>*> members;
  neural::Normalizer normalizer;
};

struct CertifyOptions {
  int split = 1;  // each physical axis of a cell split this many ways for the network bounds
  int threads = 0;  // cells in parallel, 0: every core (results do not depend on it)
  int refine = 0;   // halve a box that leaves several candidates pickable, up to this many times
  // The pairs' linear bounds by the twin network itself (neural::difference_bounds), the slower path
  // that the shared-relaxation one replaced: kept to check the fast path's certificate against.
  bool twin_bounds = false;
  // Multi-step successors: from each cell, follow the boxes of states that the policy's possible choices
  // reach for up to this many steps (while they stay clear of the constraint and the grid's edge) and
  // map only the last box back to cells. 1: one step, the cell abstraction's exact images. Regridding
  // every step lets the abstraction gain up to a cell per step on the real system; once per excursion
  // gains it once.
  int horizon = 1;
  // Adaptive subdivision: after the grid's certificate, every learnt cell it leaves uncertified is split
  // 2 x 2 (CertificationDomain::subdivided) and certified again, with the cells already certified as a
  // known invariant set that the new pieces may enter; this many times, each on the pieces the last one
  // left uncertified. Only the undecided region is bounded again, at the finer resolution.
  int subdivide = 0;
  int branches = 16;  // at most this many boxes followed per cell; past it the excursion ends early
  neural::BoundMethod bounds = neural::BoundMethod::linear;
  // Diagnostic, not a proof: the policy's actual choice at this many random states per cell, and the
  // greatest invariant set of the closed loop under those choices. Where it is large but the certified
  // set is not, the bounds are too loose; where it is small too, the policy (or the grid) is the cause.
  int samples = 0;
  std::uint64_t sample_seed = 1;
  bool prove = true;  // false: the sampled diagnostic alone (nothing certified), to size a run cheaply
  // The policy certified: 0, argmin_a Q_h; above, the first candidate in effort order (choice_order)
  // whose Q_h is within this of the smallest.
  double tie_margin = 0;
  // Called now and then from one thread with the stage, the cells done in it and its cells; returning
  // false stops the run (certify throws CertifyInterrupted: a part of the cells proves nothing).
  std::function<bool(std::string_view stage, std::size_t done, std::size_t total)> progress = nullptr;
};

struct CertifyInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The order in which the policy prefers candidates among those within the tie margin: smallest
// Euclidean norm first (the least effort; coasting before braking), ties by index.
std::vector<int> choice_order(const Eigen::MatrixXf& candidates);

// Per plane cell (a cell of the domain's plane holds a flag when every domain cell over it does), except
// `cell_certified`, per domain cell.
struct CellVerdicts {
  std::vector<std::uint8_t> cell_certified;
  std::vector<std::uint8_t> learnt;     // the network claims the cell's centre safe (min_a Q_h <= 0 at every claim observation)
  std::vector<std::uint8_t> claimed;    // the bounds show min_a Q_h <= 0 on the whole cell
  std::vector<std::uint8_t> certified;  // in the greatest invariant set of the closed loop
  std::vector<std::uint8_t> exact, doomed;
  std::size_t learnt_cells = 0, claimed_cells = 0, certified_cells = 0, exact_cells = 0;
  std::size_t learnt_doomed = 0;         // learnt-safe but certainly doomed: the network is wrong there
  std::size_t learnt_uncertified = 0;    // learnt-safe, not certified, not known doomed: the bounds cannot tell
  std::size_t certified_outside_exact = 0;
  std::vector<std::size_t> choosable_count;  // learnt cells by how many candidates the policy can pick there
  // With CertifyOptions::samples, per plane cell: invariant under the sampled choices (an estimate only),
  // and learnt plane cells by how many candidates the samples saw picked.
  std::vector<std::uint8_t> sampled_invariant;
  std::size_t sampled_invariant_cells = 0;
  std::vector<std::size_t> sampled_choice_count;
  // Per plane cell, the share of its area certified: 0 or 1 without subdivision; with it, the share of
  // its finest pieces that are certified over every layer. `certified` is share == 1.
  std::vector<double> certified_share;
  double certified_share_cells = 0;      // their sum: the certified area in cells
  // With CertifyOptions::subdivide, per level (1, 2, ...): the pieces bounded (domain cells), and the
  // plane pieces it certified over every layer where their parent was not, of which how many have
  // their centre outside the exact set.
  struct Subdivided {
    std::size_t bounded_cells = 0, certified_pieces = 0, certified_outside_exact = 0;
  };
  std::vector<Subdivided> subdivisions;
  // The finest certified plane pieces of the plane cells that are not wholly certified (box per piece,
  // lo and hi per axis): with the certified cells, where a simulation check may start.
  std::vector<std::vector<double>> piece_lo, piece_hi;
  // With subdivision on a domain whose truth depends on the grid: per plane cell, the finest level's
  // truth (all of its pieces exact); empty otherwise.
  std::vector<std::uint8_t> finest_exact;
  std::size_t boxes = 0;                 // observation boxes bounded
  double seconds = 0;
};

// Throws std::invalid_argument for a critic whose input size disagrees with the domain's, more than 32
// candidate actions, or a network the bounds do not support.
CellVerdicts certify(const CertificationDomain& domain, const SafetyCritic& critic, const CertifyOptions& options);

// The policy being certified, in float32 as the trained run computes it: at each raw observation the
// first candidate in choice_order whose ensemble-max Q_h is within `tie_margin` of the smallest (with
// margin 0, the argmin; the least effort on a tie). For simulations: whole batches.
class SafetyPolicy {
 public:
  SafetyPolicy(const SafetyCritic& critic, const Eigen::MatrixXf& candidates, int max_batch, double tie_margin = 0);
  // observations: raw, one per column (at most max_batch); writes the chosen candidate's index.
  void choose(const Eigen::MatrixXd& observations, std::vector<int>& actions);
  // The ensemble-max Q_h of one candidate at each observation, as float32 computes it.
  Eigen::VectorXd values(const Eigen::MatrixXd& observations, std::size_t candidate);

 private:
  std::vector<neural::Mlp<float>> members_;
  neural::Normalizer normalizer_;
  Eigen::MatrixXf candidates_, sa_;
  std::vector<int> order_;
  double tie_margin_;
};

}  // namespace gdcbf::experiments
