// The task tables of a report (task x method: normalised reward and cost, mean +- sample std over runs
// with 95 % t intervals, safety per seed and on the mean, the share of episodes without cost, the best
// safe reward in bold where Welch's test separates it from the next, the safe-set IoU where runs have
// one) and the average over the task groups (task_average.hpp), also over the groups where every
// method is safe, as Markdown and CSV.
#include "report_parts.hpp"

#include "gdcbf/experiments/evaluate.hpp"
#include "gdcbf/experiments/seed_statistics.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace gdcbf::experiments::report_parts {

namespace {

// A mean's 95 % interval as the tables print it ("-" for a single run).
std::string interval(const SeedSpread& s) { return std::isnan(s.ci95) ? std::string("-") : fmt::format("+- {:.3f}", s.ci95); }

}  // namespace

std::vector<std::map<std::string, TaskMeans>> write_task_tables(const Table& table, std::ostream& md, std::ostream& csv) {
  std::vector<std::map<std::string, TaskMeans>> group_means;
  for (const auto& [group, methods] : table) {
    auto& means = group_means.emplace_back();
    // The best and the next best safe mean reward: bold only where Welch's test tells them apart.
    const Cell* best = nullptr;
    const Cell* runner_up = nullptr;
    std::string best_name, runner_up_name;
    for (const auto& [method, cell] : methods) {
      const auto [r, rs, c, cs] = cell.shown();
      if (!is_safe(c)) continue;
      if (!best || r > best->shown().reward) {
        runner_up = best, runner_up_name = best_name;
        best = &cell, best_name = method;
      } else if (!runner_up || r > runner_up->shown().reward) {
        runner_up = &cell, runner_up_name = method;
      }
    }
    const double p = best && runner_up ? welch_p_value(best->reward, runner_up->reward) : NAN;
    // Without a runner-up there is nothing to tell apart; with one, Welch's test needs two runs of each.
    const bool bold = best && (!runner_up || p < 0.05);
    bool any_iou = false;
    for (const auto& [method, cell] : methods) any_iou = any_iou || !cell.iou.empty();
    md << fmt::format("### {}\n\n| method | runs | normalised reward | 95 % CI | normalised cost | 95 % CI | safe seeds | "
                      "episodes without cost | |{}\n|---|---|---|---|---|---|---|---|---|{}\n",
                      group.heading(), any_iou ? " safe-set IoU |" : "", any_iou ? "---|" : "");
    for (const auto& [method, cell] : methods) {
      const auto [r, rs, c, cs] = cell.shown();
      means[method] = {r, c};
      const bool safe = is_safe(c);
      const std::string reward = fmt::format("{:.3f} +- {:.3f}", r, rs);
      std::string iou;
      if (any_iou) {
        const auto [m, sd] = mean_and_std(cell.iou);
        iou = cell.iou.empty() ? " |" : fmt::format(" {:.3f} +- {:.3f} |", m, sd);
      }
      const double zero_cost = seed_spread(cell.zero_cost).mean;
      const SeedSpread reward_spread = seed_spread(cell.reward), cost_spread = seed_spread(cell.cost);
      md << fmt::format("| {} | {} | {} | {} | {:.3f} +- {:.3f} | {} | {}/{} | {} | {} |{}\n", method, cell.reward.size(),
                        bold && &cell == best ? "**" + reward + "**" : reward, interval(reward_spread), c, cs, interval(cost_spread),
                        cell.safe_runs(), cell.reward.size(), std::isnan(zero_cost) ? std::string("-") : fmt::format("{:.2f}", zero_cost),
                        safe ? "safe" : "UNSAFE", iou);
      csv << fmt::format("{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{:.6g},{:.6g},{},{:.6g}\n", group.task, group.data, csv_field(method),
                         cell.reward.size(), r, rs, c, cs, safe ? 1 : 0,
                         cell.iou.empty() ? std::string() : fmt::format("{:.6g}", mean_and_std(cell.iou).first),
                         reward_spread.ci95, cost_spread.ci95, cell.safe_runs(), zero_cost);
    }
    if (best && runner_up && !std::isnan(p))
      md << fmt::format("\nBest safe reward {} against {}: Welch's two-sided p = {:.2g}{}.\n", best_name, runner_up_name, p,
                        bold ? "" : ", not distinguishable at 0.05: no bold");
    else if (best && runner_up)
      md << fmt::format("\nBest safe reward {} against {}: Welch's test needs two runs of each: no bold.\n", best_name, runner_up_name);
    md << '\n';
  }
  return group_means;
}

const char* const average_csv_header =
    "method,tasks,safe_tasks,normalized_reward_mean,normalized_reward_std,normalized_cost_mean,normalized_cost_std,safe\n";

void write_average_table(const std::vector<std::map<std::string, TaskMeans>>& group_means, std::size_t groups,
                         std::ostream& md, std::ostream& csv) {
  if (groups >= 2) {  // over one group it would repeat the group's table
    const std::vector<MethodAverage> average = average_over_tasks(group_means);
    double best = -INFINITY;
    for (const auto& row : average)
      if (is_safe(row.cost_mean)) best = std::max(best, row.reward_mean);
    md << fmt::format("### Average over the {} task groups above\n\nMean +- std over the groups of each method's means; "
                      "safe on: the groups where its mean\nnormalised cost is within the limit.\n\n"
                      "| method | tasks | normalised reward | normalised cost | safe on | |\n|---|---|---|---|---|---|\n",
                      groups);
    for (const auto& row : average) {
      const bool safe = is_safe(row.cost_mean);
      const std::string reward = fmt::format("{:.3f} +- {:.3f}", row.reward_mean, row.reward_std);
      md << fmt::format("| {} | {} | {} | {:.3f} +- {:.3f} | {} of {} | {} |\n", row.method, row.tasks,
                        safe && row.reward_mean == best ? "**" + reward + "**" : reward, row.cost_mean, row.cost_std,
                        row.safe_tasks, row.tasks, safe ? "safe" : "UNSAFE");
      csv << fmt::format("{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{}\n", csv_field(row.method), row.tasks, row.safe_tasks,
                                 row.reward_mean, row.reward_std, row.cost_mean, row.cost_std, safe ? 1 : 0);
    }
    md << '\n';
    // The average over the groups where every method compared there is safe: there, rewards are
    // compared between safe policies only.
    std::vector<std::map<std::string, TaskMeans>> all_safe;
    for (const auto& means : group_means)
      if (std::all_of(means.begin(), means.end(), [](const auto& m) { return is_safe(m.second.cost); })) all_safe.push_back(means);
    if (all_safe.empty() && group_means.size() > 1)
      md << fmt::format("No task group has every method safe: there is no average over safe groups.\n\n");
    if (!all_safe.empty() && all_safe.size() < group_means.size()) {
      md << fmt::format("Over the {} of {} task groups where every method is safe:\n\n"
                        "| method | tasks | normalised reward | normalised cost |\n|---|---|---|---|\n",
                        all_safe.size(), group_means.size());
      for (const auto& row : average_over_tasks(all_safe))
        md << fmt::format("| {} | {} | {:.3f} +- {:.3f} | {:.3f} +- {:.3f} |\n", row.method, row.tasks, row.reward_mean,
                          row.reward_std, row.cost_mean, row.cost_std);
      md << '\n';
    }
  }
}

}  // namespace gdcbf::experiments::report_parts
