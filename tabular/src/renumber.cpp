#include "gdcbf/tabular/renumber.hpp"

#include "huge_pages.hpp"

#include "transition_edges.hpp"

#include <boost/graph/breadth_first_search.hpp>

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>

namespace gdcbf::tabular {
namespace {

struct StateEdge {
  std::pair<Index, Index> operator()(const Model& m, Index s, Index, Index t) const { return {s, m.successor[t]}; }
};

struct RecordDiscovery : boost::default_bfs_visitor {
  std::vector<Index>* order;
  template <class Vertex, class Graph>
  void discover_vertex(Vertex v, const Graph&) const {
    order->push_back(static_cast<Index>(v));
  }
};

}  // namespace

std::vector<Index> breadth_first_order(const Model& m) {
  const auto n = static_cast<Index>(m.num_states());
  const detail::IndexGraph graph = detail::graph_of_transitions<StateEdge>(m, n);
  std::vector<Index> order;
  order.reserve(n);
  std::vector<boost::default_color_type> color(n, boost::white_color);
  const auto colors = boost::make_iterator_property_map(color.begin(), get(boost::vertex_index, graph));
  boost::queue<Index> queue;
  RecordDiscovery visitor;
  visitor.order = &order;
  // Initial states first, then whatever they do not reach, in index order.
  const auto visit_from = [&](Index root) {
    if (color[root] == boost::white_color) boost::breadth_first_visit(graph, root, queue, visitor, colors);
  };
  for (Index s = 0; s < n; ++s)
    if (m.initial[s]) visit_from(s);
  for (Index s = 0; s < n; ++s) visit_from(s);
  return order;
}

std::vector<Index> shuffled_order(std::size_t num_states, std::uint64_t seed) {
  std::vector<Index> order(num_states);
  std::iota(order.begin(), order.end(), Index{0});
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  return order;
}

Renumbering renumber_states(const Model& m, std::span<const Index> new_to_old) {
  const std::size_t n = m.num_states();
  if (new_to_old.size() != n) throw std::invalid_argument("renumber_states: the order must list every state once");
  std::vector<Index> old_to_new(n, static_cast<Index>(n));
  for (Index k = 0; k < n; ++k) {
    if (new_to_old[k] >= n || old_to_new[new_to_old[k]] != n)
      throw std::invalid_argument("renumber_states: the order must list every state once");
    old_to_new[new_to_old[k]] = k;
  }
  Renumbering r;
  Model& d = r.model;
  d.name = m.name;
  d.gamma = m.gamma;
  d.cost_scale = m.cost_scale;
  d.action_names = m.action_names;
  r.old_state.assign(new_to_old.begin(), new_to_old.end());
  reserve_on_huge_pages(r.old_choice, m.num_choices());
  reserve_on_huge_pages(d.successor, m.num_transitions());
  reserve_on_huge_pages(d.probability, m.num_transitions());
  d.state_names.reserve(n);
  d.initial.reserve(n);
  d.choice_begin.reserve(n + 1);
  d.choice_begin.push_back(0);
  d.transition_begin.reserve(m.num_choices() + 1);
  d.transition_begin.push_back(0);
  std::string name;  // a default name's text
  for (Index k = 0; k < n; ++k) {
    const Index s = new_to_old[k];
    d.state_names.push_back(m.state_names.view(s, name));
    d.initial.push_back(m.initial[s]);
    if (!m.position.empty()) d.position.push_back(m.position[s]);
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) {
      r.old_choice.push_back(c);
      d.choice_action.push_back(m.choice_action[c]);
      d.h.push_back(m.h[c]);
      d.reward.push_back(m.reward[c]);
      d.cost.push_back(m.cost[c]);
      for (Index t = m.first_transition(c); t < m.end_transition(c); ++t) {
        d.successor.push_back(old_to_new[m.successor[t]]);
        d.probability.push_back(m.probability[t]);
      }
      d.transition_begin.push_back(static_cast<Index>(d.successor.size()));
    }
    d.choice_begin.push_back(static_cast<Index>(d.h.size()));
  }
  return r;
}

Solution restore_order(const Renumbering& r, const Solution& solution) {
  Solution back = solution;
  for (Index k = 0; k < r.old_choice.size(); ++k) back.q[r.old_choice[k]] = solution.q[k];
  for (Index k = 0; k < r.old_state.size(); ++k) back.v[r.old_state[k]] = solution.v[k];
  return back;
}

}  // namespace gdcbf::tabular
