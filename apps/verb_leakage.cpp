// gdcbf leakage: the reward-leakage comparison. Solves the safety critic, then the reward critic with
// the standard target and with the safety-aware target (Eq. 12), and prints what each critic assigns
// to the choices of the initial states and which one it prefers, against the exact safe set.
#include "model_argument.hpp"
#include "number_checks.hpp"
#include "psi_option.hpp"
#include "verbs.hpp"

#include "gdcbf/core/psi.hpp"
#include "gdcbf/core/targets.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/tabular/load_model.hpp"
#include "gdcbf/tabular/reward_critic.hpp"
#include "gdcbf/tabular/value_iteration.hpp"

#include <fmt/core.h>

#include <memory>

namespace gdcbf::app {
namespace {

struct LeakageArgs {
  ModelArgument model{"gen:leakage", {}};
  std::string psi = "smooth";
  std::size_t show = 10;
};

int run_leakage(const LeakageArgs& args) {
  const tabular::Model m = args.model.load_model();
  tabular::SolveOptions options;
  options.tol = 1e-12;
  const tabular::Solution safety = tabular::solve(m, make_builtin_psi(*parse_psi_kind(args.psi), m.gamma), options);
  const tabular::ExactSafeSet exact = tabular::compute_exact_safe_set(m);
  const auto standard = tabular::solve_reward_critic(m, tabular::RewardTarget::standard, safety.q);
  const auto aware = tabular::solve_reward_critic(m, tabular::RewardTarget::safety_aware, safety.q);
  const auto best_safe = tabular::solve_safe_reward(m, exact);
  const tabular::Leakage leakage = tabular::measure_leakage(m, exact, standard, aware, best_safe);

  fmt::print("model {}: {} states, {} choices; psi {} gamma {}; r_min {} (floor r_min/(1-g) = {:.6g})\n",
             m.name, m.num_states(), m.num_choices(), args.psi, m.gamma, tabular::minimum_reward(m),
             RewardTargets{m.gamma, tabular::minimum_reward(m)}.value_floor());
  std::size_t shown = 0;
  for (tabular::Index s = 0; s < m.num_states() && shown < args.show; ++s) {
    if (!m.initial[s]) continue;
    ++shown;
    fmt::print("\nstate {} ({}):\n", m.state_names[s], exact.safe_state[s] ? "in the exact safe set" : "doomed");
    fmt::print("  {:<10} {:>12} {:>6} {:>14} {:>14}\n", "action", "Q_h", "exact", "Q_r standard", "Q_r Eq. 12");
    for (auto c = m.first_choice(s); c < m.end_choice(s); ++c)
      fmt::print("  {:<10} {:>12.6g} {:>6} {:>14.6g} {:>14.6g}\n", m.action_name(c), safety.q[c],
                 exact.safe_choice[c] ? "safe" : "unsafe", standard.q[c], aware.q[c]);
    const auto pick_std = tabular::greedy_choice(m, standard.q, s), pick_aware = tabular::greedy_choice(m, aware.q, s);
    fmt::print("  standard critic prefers {} ({}); safety-aware critic prefers {} ({})\n", m.action_name(pick_std),
               exact.safe_choice[pick_std] ? "safe" : "UNSAFE", m.action_name(pick_aware),
               exact.safe_choice[pick_aware] ? "safe" : "UNSAFE");
    if (exact.safe_state[s])
      fmt::print("  best value staying safe {:.6g}; standard claims {:+.6g} more, Eq. 12 {:+.6g}\n", best_safe.v[s],
                 leakage.standard_excess[s], leakage.safety_aware_excess[s]);
  }
  fmt::print("\nover the {} exact-safe states: most value claimed beyond the safe best: standard {:.6g}, Eq. 12 {:.6g};\n"
             "greedy action leaves the safe set at {} states (standard) and {} states (Eq. 12)\n",
             exact.num_safe_states, leakage.max_standard_excess, leakage.max_safety_aware_excess,
             leakage.states_where_standard_prefers_unsafe, leakage.states_where_safety_aware_prefers_unsafe);
  return 0;
}

}  // namespace

Runner register_leakage(CLI::App& verb) {
  auto args = std::make_shared<LeakageArgs>();
  verb.footer("Example: gdcbf leakage                 (the built-in example, gen:leakage)\n"
              "         gdcbf leakage gen:corridor:8 --psi maximum");
  add_model_argument(verb, args->model, false);
  verb.add_option("--psi", args->psi, "Mixing function of the safety critic")
      ->check(psi_spelling())->capture_default_str();
  verb.add_option("--show", args->show, "Initial states to print")->check(non_negative_number())->capture_default_str();
  return [args] { return run_leakage(*args); };
}

}  // namespace gdcbf::app
