#include "gdcbf/tabular/exact_safe_set.hpp"

#include "huge_pages.hpp"

#include "transition_edges.hpp"

#include <utility>
#include <vector>

namespace gdcbf::tabular {
namespace {

// The predecessor relation as a bipartite graph: vertices 0..n-1 are states, n..n+m-1 choices; an edge
// runs from a state to every choice that has it as a successor, so out_edges(s) are s's predecessors.
struct PredecessorEdge {
  std::pair<Index, Index> operator()(const Model& m, Index, Index c, Index t) const {
    return {m.successor[t], static_cast<Index>(m.num_states()) + c};
  }
};

// Measured on the 1e6-state benchmark grid: Boost's multi-pass constructor takes 70 ms, the in-place
// one 110 ms on the grid and 5 s on random successors (its permutation cycles miss the cache at every step).
detail::IndexGraph predecessor_graph(const Model& m) {
  return detail::graph_of_transitions<PredecessorEdge>(m, m.num_states() + m.num_choices());
}

}  // namespace

ExactSafeSet compute_exact_safe_set(const Model& m) {
  const Index n = static_cast<Index>(m.num_states());
  const Index nc = static_cast<Index>(m.num_choices());
  ExactSafeSet r;
  reserve_on_huge_pages(r.safe_choice, nc);
  reserve_on_huge_pages(r.choice_steps, nc);
  r.safe_choice.assign(nc, 1);
  r.safe_state.assign(n, 1);
  r.choice_steps.assign(nc, ExactSafeSet::never);
  r.state_steps.assign(n, ExactSafeSet::never);
  std::vector<Index> safe_choices_left(n);
  std::vector<Index> dead;  // states whose every choice is doomed, in order of their steps (BFS layers)
  dead.reserve(n);
  std::vector<Index> owner;  // the state of each choice, looked up once per doomed choice
  reserve_on_huge_pages(owner, nc);
  owner.resize(nc);
  for (Index s = 0; s < n; ++s)
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) owner[c] = s;

  // A state's steps are the round in which its last choice fell; rounds only grow along the queue.
  const auto doom_choice = [&](Index c, std::uint32_t steps) {
    r.safe_choice[c] = 0;
    r.choice_steps[c] = steps;
    const Index s = owner[c];
    if (--safe_choices_left[s] == 0) {
      r.safe_state[s] = 0;
      r.state_steps[s] = steps;
      dead.push_back(s);
    }
  };

  for (Index s = 0; s < n; ++s) safe_choices_left[s] = m.end_choice(s) - m.first_choice(s);
  for (Index c = 0; c < nc; ++c)
    if (m.h[c] > 0.0) doom_choice(c, 0);

  const detail::IndexGraph graph = predecessor_graph(m);
  for (std::size_t head = 0; head < dead.size(); ++head) {
    const Index s = dead[head];
    for (auto [e, end] = out_edges(s, graph); e != end; ++e) {
      const Index c = static_cast<Index>(target(*e, graph)) - n;
      if (r.safe_choice[c]) doom_choice(c, r.state_steps[s] + 1);
    }
  }
  for (Index c = 0; c < nc; ++c) r.num_safe_choices += r.safe_choice[c];
  for (Index s = 0; s < n; ++s) r.num_safe_states += r.safe_state[s];
  return r;
}

}  // namespace gdcbf::tabular
