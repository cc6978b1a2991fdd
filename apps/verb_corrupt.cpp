// gdcbf corrupt: hide the costs of a share of the high-cost, high-return episodes (DSRL's outlier
// option, neural/tasks/corrupt.hpp) and write the result; the input is never overwritten.
#include "number_checks.hpp"
#include "verbs.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/experiments/corrupt.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <memory>

namespace gdcbf::app {
namespace {

struct CorruptArgs {
  std::string in, out;
  double share = 0.1, cost_limit = 0;
  std::uint64_t seed = 0;
};

int run_corrupt(const CorruptArgs& args) {
  if (std::filesystem::exists(args.out) && std::filesystem::equivalent(args.in, args.out))
    throw InputError(args.out, "", "the output must not be the input");
  neural::Dataset data = neural::read_dataset(args.in);
  double limit = args.cost_limit;
  if (limit <= 0) {
    const auto it = data.attributes.find("cost_limit");
    limit = it != data.attributes.end() ? std::stod(it->second) : 10.0;
  }
  const auto report = experiments::corrupt_costs(data, args.share, limit, args.seed);
  neural::write_dataset(data, args.out);
  fmt::print("wrote {}: {} of {} candidate episodes (cost >= half the largest, return in the upper half) mislabelled "
             "(costs hidden but < {} steps, rewards x 1.5; seed {})\n",
             args.out, report.corrupted.size(), report.candidates, limit, args.seed);
  return 0;
}

}  // namespace

Runner register_corrupt(CLI::App& verb) {
  auto args = std::make_shared<CorruptArgs>();
  verb.footer("Example: gdcbf corrupt di.h5 --mislabel 0.2 -o di-mislabelled.h5");
  verb.add_option("data", args->in, "Dataset (DSRL HDF5 layout)")->required()->check(CLI::ExistingFile);
  verb.add_option("--mislabel", args->share, "Share F of the candidate episodes to mislabel")
      ->check(number_from(0.0, 1.0))->capture_default_str();
  verb.add_option("--cost-limit", args->cost_limit, "Cost limit (default: the dataset's attribute, else 10)")->check(non_negative_number());
  verb.add_option("--seed", args->seed, "Seed")->check(non_negative_number())->capture_default_str();
  verb.add_option("-o,--out", args->out, "Output dataset")->required();
  return [args] { return run_corrupt(*args); };
}

}  // namespace gdcbf::app
