// The runs of a report: each directory once, its agent's settings as the trainer reads them, one label
// per method (method_labels), and a picture name per run.
#include "report_parts.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/neural/agent_config.hpp"
#include "gdcbf/neural/run_settings.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <fstream>

namespace gdcbf::experiments {
namespace {

// The method a run stands for: what distinguishes runs of the same algorithm, not the seed.
std::string method_of(const nlohmann::json& config) {
  if (const std::string named = config.value("method", ""); !named.empty()) return named;
  std::string m = config.value("psi", "?") + "/" + config.value("reward_target", "?") + "/" + config.value("qh_loss", "?");
  if (config.value("public_code_psi", false)) m += "/code-psi";
  return m;
}

}  // namespace

// One label per run: runs whose configurations agree but for the seed share a label (they are seeds of
// one method); runs that share method_of but differ in other settings get those settings appended
// ("smooth/safety-aware/l1 tau_h=0.05"), so that they are not averaged together.
std::vector<std::string> method_labels(std::vector<nlohmann::json> configs) {
  for (auto& c : configs) c.erase("seed");
  std::map<std::string, std::vector<const nlohmann::json*>> by_method;  // distinct configurations
  for (const auto& c : configs) {
    auto& distinct = by_method[method_of(c)];
    if (std::none_of(distinct.begin(), distinct.end(), [&](const nlohmann::json* d) { return *d == c; }))
      distinct.push_back(&c);
  }
  std::vector<std::string> labels;
  for (const auto& c : configs) {
    std::string label = method_of(c);
    const auto& distinct = by_method[label];
    for (const auto& [key, value] : c.items())
      if (std::any_of(distinct.begin(), distinct.end(), [&](const nlohmann::json* d) { return d->value(key, nlohmann::json()) != value; }))
        label += " " + key + "=" + value.dump();
    labels.push_back(label);
  }
  return labels;
}

namespace report_parts {

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), "", fmt::format("not valid JSON ({})", e.what()));
  }
}

std::vector<fs::path> json_files_of_run(const fs::path& run, const std::string& prefix) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(run))
    if (entry.path().filename().string().rfind(prefix, 0) == 0 && entry.path().extension() == ".json")
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// A CSV field, quoted (RFC 4180) only when it holds a comma or a quote: a label such as hidden=[64,64].
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

std::vector<ReportRun> load_runs(const std::vector<std::string>& dirs) {
  std::vector<fs::path> runs;
  std::vector<nlohmann::json> configs;
  for (const auto& dir : dirs) {
    fs::path run = fs::path(dir).lexically_normal();
    if (run.filename().empty()) run = run.parent_path();  // "runs/di/"
    if (!fs::exists(run / "config.json")) throw InputError(dir, "", "not a run directory (no config.json)");
    // The same run twice would count twice in the averages and draw its pictures over each other.
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(run, ec);
    for (const fs::path& seen : runs)
      if (!ec && fs::weakly_canonical(seen, ec) == canonical)
        throw InputError(dir, "", fmt::format("given twice (also as {}): it would count twice in the averages", seen.string()));
    // The agent's settings as the trainer reads them: keys an older run did not write get their
    // defaults, so that runs of one method from before and after a new setting still share a row; the
    // budget and the data (a record's other keys) differ between tasks and do not name a method.
    nlohmann::json config = read_json(run / "config.json");
    try {
      config = nlohmann::json::parse(neural::config_to_json(neural::agent_config_of_record(config.dump())));
    } catch (const std::exception&) {
      // not a configuration this version reads: compared as written
    }
    configs.push_back(std::move(config));
    runs.push_back(run);
  }
  const std::vector<std::string> labels = method_labels(configs);
  // Picture names: the shortest tail of each run's path that no other run shares ("iql-base-seed1").
  const auto tail_of = [](const fs::path& path, std::size_t take) {
    std::vector<std::string> parts;
    for (const auto& part : path) parts.push_back(part.string());
    std::string tail;
    for (std::size_t k = parts.size() > take ? parts.size() - take : 0; k < parts.size(); ++k)
      tail += (tail.empty() ? "" : "-") + parts[k];
    return tail;
  };
  std::vector<std::string> names(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::size_t depth = std::size_t(std::distance(runs[i].begin(), runs[i].end()));
    for (std::size_t take = 1; take <= depth; ++take) {
      names[i] = tail_of(runs[i], take);
      bool unique = true;
      for (std::size_t j = 0; j < runs.size() && unique; ++j) unique = j == i || tail_of(runs[j], take) != names[i];
      if (unique) break;
    }
  }
  std::vector<ReportRun> out;
  for (std::size_t i = 0; i < runs.size(); ++i) out.push_back({runs[i], configs[i], labels[i], names[i]});
  return out;
}

}  // namespace report_parts
}  // namespace gdcbf::experiments
