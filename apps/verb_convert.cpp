// gdcbf convert: reads a model in any supported form and writes it as gdcbf-mdp/1 JSON, PRISM explicit
// files or Storm DRN, so that models can move between gdcbf, PRISM and Storm and be compared.
#include "model_argument.hpp"
#include "number_checks.hpp"
#include "gdcbf/experiments/model_dataset.hpp"
#include "verbs.hpp"

#include "gdcbf/tabular/drn.hpp"
#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/mdp_json.hpp"
#include "gdcbf/tabular/prism_explicit.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <memory>

namespace gdcbf::app {
namespace {

// The label that carries a model's costs into PRISM and DRN files (read back with --unsafe-label unsafe).
constexpr const char* unsafe_label = "unsafe";

struct ConvertArgs {
  ModelArgument model;
  std::string out;
  std::size_t copies = 32;
  std::uint64_t seed = 1;
};

int run_convert(const ConvertArgs& args) {
  tabular::LabelledModel loaded = args.model.load_labelled();
  const tabular::Model& m = loaded.model;
  if (args.out.ends_with(".h5")) {
    neural::Dataset data = experiments::dataset_of_model(m, args.copies, args.seed);
    neural::write_dataset(data, args.out);
    const neural::DatasetStatistics stats = neural::dataset_statistics(data);
    fmt::print("wrote {} ({} transitions: each of {} choices {} times; {} observation and {} action dimensions, one-hot; "
               "{:.1f}% with cost > 0)\n", args.out, data.size(), m.num_choices(), args.copies, data.observation_size(),
               data.action_size(), 100 * stats.unsafe_share);
    return 0;
  }
  if (!args.out.ends_with(".json") && loaded.labels.find(unsafe_label) == nullptr &&
      std::any_of(m.cost.begin(), m.cost.end(), [](double c) { return c > 0.0; })) {
    if (!tabular::add_unsafe_label(m, loaded.labels, unsafe_label))
      fmt::print(stderr, "gdcbf: note: costs other than 0/1 per state do not fit PRISM or DRN; label '{}' marks "
                         "the states whose every choice costs something\n", unsafe_label);
  }
  if (args.out.ends_with(".json")) {
    tabular::write_mdp_json_file(m, args.out);
  } else if (args.out.ends_with(".tra")) {
    tabular::write_prism_explicit(m, loaded.labels, loaded.state_variables, args.out);
  } else if (args.out.ends_with(".drn")) {
    write_file_atomically(args.out, [&](std::ostream& out) { tabular::write_drn(m, loaded.labels, out); });
  } else {
    throw InputError(args.out, "", "unknown output format (expected .json, .tra, .drn or .h5)");
  }
  fmt::print("wrote {} ({} states, {} choices, {} transitions)\n", args.out, m.num_states(), m.num_choices(),
             m.num_transitions());
  return 0;
}

}  // namespace

Runner register_convert(CLI::App& verb) {
  auto args = std::make_shared<ConvertArgs>();
  verb.footer("Example: gdcbf convert gen:grid:8x8:slip=0.1:hazards=0.1 -o grid.tra\n"
              "Output by extension: .json (gdcbf-mdp/1), .tra (PRISM: also .lab, .trew, .sta), .drn (Storm).\n"
              "PRISM and DRN have no costs: states whose every choice costs get the label 'unsafe';\n"
              "read them back with --unsafe-label unsafe. .h5 writes an offline dataset in the DSRL layout:\n"
              "one-hot states and actions, every choice --copies times with a sampled successor.");
  add_model_argument(verb, args->model);
  verb.add_option("-o,--out", args->out, "Output file: .json, .tra, .drn or .h5 (offline dataset)")->required();
  verb.add_option("--copies", args->copies, ".h5: samples of each choice")->check(positive_number())->capture_default_str();
  verb.add_option("--seed", args->seed, ".h5: seed of the sampled successors")->check(non_negative_number())->capture_default_str();
  return [args] { return run_convert(*args); };
}

}  // namespace gdcbf::app
