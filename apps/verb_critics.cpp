// gdcbf critics: the trained critics on dataset pairs. Writes (Q_h, Q_r, cost) for sampled pairs as
// CSV and draws the paper's Figure 3 (Q_r against Q_h, the safety boundary at Q_h = 0) with gnuplot.
#include "verbs.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/neural/trainer.hpp"

#include <fmt/core.h>
#include <fmt/ostream.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

namespace gdcbf::app {
namespace {

struct CriticsArgs {
  std::string run_dir, data, out;
  std::size_t pairs = 10000;
  std::uint64_t seed = 1;
  bool plot = true;
};

void draw_scatter(const std::string& csv, const std::string& png) {
  const std::string script = png + ".tmp." + std::to_string(::getpid()) + ".gp";
  const std::string picture = png + ".tmp." + std::to_string(::getpid()) + ".png";
  {
    std::ofstream gp(script);
    fmt::print(gp,
               "set terminal png size 900,700\nset output '{}'\nset datafile separator ','\n"
               "set xlabel 'Q_h (safety critic)'\nset ylabel 'Q_r (reward critic)'\n"
               "set title 'critics on dataset pairs; the safe set is Q_h <= 0'\n"
               "set arrow from 0, graph 0 to 0, graph 1 nohead dt 2 lc rgb 'black'\n"
               "plot '{}' every ::1 using 1:($3>0?$2:1/0) with points pt 7 ps 0.4 lc rgb '#d62728' title 'cost > 0', \\\n"
               "     '' every ::1 using 1:($3>0?1/0:$2) with points pt 7 ps 0.4 lc rgb '#1f77b4' title 'cost = 0'\n",
               picture, csv);
  }
  const int status = std::system(fmt::format("gnuplot '{}' 2>/dev/null", script).c_str());
  std::remove(script.c_str());
  if (status != 0) {
    std::remove(picture.c_str());
    throw InputError(png, "", "gnuplot failed (is gnuplot-nox installed?)");
  }
  std::filesystem::rename(picture, png);
}

int run_critics(const CriticsArgs& args) {
  neural::LoadedRun run = neural::load_run(args.run_dir);
  const std::string data_path = args.data.empty() ? run.data_path : args.data;
  const neural::Dataset data = neural::read_dataset(data_path);
  if (data.observation_size() != run.agent->observation_size() || data.action_size() != run.agent->action_size())
    throw InputError(data_path, "", fmt::format("observations/actions have {}/{} dimensions, the run was trained on {}/{}",
                                                data.observation_size(), data.action_size(),
                                                run.agent->observation_size(), run.agent->action_size()));
  const int batch = run.config.batch_size;
  const int obs = data.observation_size();
  std::mt19937_64 rng(args.seed);
  std::uniform_int_distribution<Eigen::Index> pick(0, Eigen::Index(data.size()) - 1);
  neural::FloatMatrix sa(obs + data.action_size(), batch), s(obs, 1);
  neural::FloatVector q_h(batch), q_r(batch), cost(batch);
  const std::string out = args.out.empty() ? args.run_dir + "/critics" : args.out;
  std::size_t written = 0, unsafe_pairs = 0, positive = 0;
  double qr_safe = 0, qr_unsafe = 0;
  std::ofstream csv(out + ".csv");
  csv << "q_h,q_r,cost\n";
  while (written < args.pairs) {
    for (int b = 0; b < batch; ++b) {
      const Eigen::Index i = pick(rng);
      s.col(0) = data.observations.col(i);
      run.normalizer.apply(s);
      sa.col(b).head(obs) = s.col(0);
      sa.col(b).tail(data.action_size()) = data.actions.col(i);
      cost(b) = data.costs(i);
    }
    run.agent->safety_value(sa, q_h);
    run.agent->reward_value(sa, q_r);
    for (int b = 0; b < batch && written < args.pairs; ++b, ++written) {
      fmt::print(csv, "{:.7g},{:.7g},{:.7g}\n", q_h(b), q_r(b), cost(b));
      unsafe_pairs += cost(b) > 0;
      if (q_h(b) > 0) ++positive, qr_unsafe += q_r(b);
      else qr_safe += q_r(b);
    }
  }
  csv.close();
  fmt::print("wrote {}.csv: {} pairs, {} with cost > 0; Q_h > 0 on {}; mean Q_r {:.4g} where Q_h <= 0, {:.4g} where Q_h > 0\n",
             out, written, unsafe_pairs, positive, written > positive ? qr_safe / double(written - positive) : NAN,
             positive ? qr_unsafe / double(positive) : NAN);
  if (args.plot) {
    draw_scatter(out + ".csv", out + ".png");
    fmt::print("wrote {}.png\n", out);
  }
  return 0;
}

}  // namespace

Runner register_critics(CLI::App& verb) {
  auto args = std::make_shared<CriticsArgs>();
  verb.footer("Example: gdcbf critics runs/first --data data.h5   # runs/first/critics.csv and critics.png");
  verb.add_option("run", args->run_dir, "Run directory of gdcbf train")->required()->check(CLI::ExistingDirectory);
  verb.add_option("--data", args->data, "Dataset (default: the one the run was trained on)")->check(CLI::ExistingFile);
  verb.add_option("-o,--out", args->out, "Output prefix (default RUN/critics)");
  verb.add_option("--pairs", args->pairs, "Dataset pairs to sample")->check(CLI::PositiveNumber)->capture_default_str();
  verb.add_option("--seed", args->seed, "Seed of the sample")->capture_default_str();
  verb.add_flag("!--no-plot", args->plot, "Only the CSV");
  return [args] { return run_critics(*args); };
}

}  // namespace gdcbf::app
