// The task tables of a report (task x method: normalised reward and cost, mean +- std over runs, the best
// safe reward in bold, unsafe flagged, the safe-set IoU where runs have one) and the average over the
// task groups (task_average.hpp), as Markdown and CSV.
#include "report_parts.hpp"

#include "gdcbf/experiments/evaluate.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace gdcbf::experiments::report_parts {

std::vector<std::map<std::string, TaskMeans>> write_task_tables(const Table& table, std::ostream& md, std::ostream& csv) {
  std::vector<std::map<std::string, TaskMeans>> group_means;
  for (const auto& [group, methods] : table) {
    auto& means = group_means.emplace_back();
    double best = -INFINITY;
    for (const auto& [method, cell] : methods) {
      const auto [r, rs, c, cs] = cell.shown();
      if (is_safe(c)) best = std::max(best, r);
    }
    bool any_iou = false;
    for (const auto& [method, cell] : methods) any_iou = any_iou || !cell.iou.empty();
    md << fmt::format("### {}\n\n| method | runs | normalised reward | normalised cost | |{}\n|---|---|---|---|---|{}\n",
                      group.heading(),
                      any_iou ? " safe-set IoU |" : "", any_iou ? "---|" : "");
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
      md << fmt::format("| {} | {} | {} | {:.3f} +- {:.3f} | {} |{}\n", method, cell.reward.size(),
                        safe && r == best ? "**" + reward + "**" : reward, c, cs, safe ? "safe" : "UNSAFE", iou);
      csv << fmt::format("{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{}\n", group.task, group.data, csv_field(method), cell.reward.size(), r, rs, c, cs,
                         safe ? 1 : 0, cell.iou.empty() ? std::string() : fmt::format("{:.6g}", mean_and_std(cell.iou).first));
    }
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
  }
}

}  // namespace gdcbf::experiments::report_parts
