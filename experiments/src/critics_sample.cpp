#include "gdcbf/experiments/critics_sample.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/neural/trainer.hpp"
#include "gdcbf/tabular/file_io.hpp"

#include <fmt/ostream.h>

#include <cmath>
#include <random>

namespace gdcbf::experiments {

CriticsSample sample_critics(const std::string& run_dir, const std::string& data_arg, const std::string& csv,
                             std::size_t pairs, std::uint64_t seed) {
  neural::LoadedRun run = neural::load_run(run_dir);
  const std::string data_path = data_arg.empty() ? run.data_path : data_arg;
  const neural::Dataset data = neural::read_dataset(data_path);
  if (data.observation_size() != run.agent->observation_size() || data.action_size() != run.agent->action_size())
    throw InputError(data_path, "", fmt::format("observations/actions have {}/{} dimensions, the run was trained on {}/{}",
                                                data.observation_size(), data.action_size(),
                                                run.agent->observation_size(), run.agent->action_size()));
  const int batch = run.config.batch_size;
  const int obs = data.observation_size();
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<Eigen::Index> pick(0, Eigen::Index(data.size()) - 1);
  neural::FloatMatrix sa(obs + data.action_size(), batch), s(obs, 1);
  neural::FloatVector q_h(batch), q_r(batch), cost(batch);
  CriticsSample r;
  double qr_safe = 0, qr_unsafe = 0;
  tabular::write_file_atomically(csv, [&](std::ostream& out) {
    out << "q_h,q_r,cost\n";
    while (r.pairs < pairs) {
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
      for (int b = 0; b < batch && r.pairs < pairs; ++b, ++r.pairs) {
        fmt::print(out, "{:.7g},{:.7g},{:.7g}\n", q_h(b), q_r(b), cost(b));
        r.unsafe_pairs += cost(b) > 0;
        if (q_h(b) > 0) ++r.positive, qr_unsafe += q_r(b);
        else qr_safe += q_r(b);
      }
    }
  });
  r.mean_qr_safe = r.pairs > r.positive ? qr_safe / double(r.pairs - r.positive) : NAN;
  r.mean_qr_unsafe = r.positive ? qr_unsafe / double(r.positive) : NAN;
  return r;
}

}  // namespace gdcbf::experiments
