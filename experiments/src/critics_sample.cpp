#include "gdcbf/experiments/critics_sample.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/neural/trainer.hpp"
#include "gdcbf/core/atomic_file.hpp"

#include <fmt/ostream.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace gdcbf::experiments {

namespace {

// The dataset rows to evaluate: a seeded uniform sample, or one episode's rows in order.
std::vector<Eigen::Index> chosen_rows(const neural::Dataset& data, const CriticsRequest& request) {
  std::vector<Eigen::Index> rows;
  if (request.episode) {
    const auto episodes = neural::dataset_statistics(data).episodes;
    if (*request.episode >= episodes.size())
      throw InputError(data.source, "", fmt::format("episode {} asked for, the dataset has {} (0 to {})", *request.episode,
                                                    episodes.size(), episodes.size() - 1));
    const neural::Episode& e = episodes[*request.episode];
    for (std::size_t i = e.begin; i < e.end; ++i) rows.push_back(Eigen::Index(i));
    return rows;
  }
  std::mt19937_64 rng(request.seed);
  std::uniform_int_distribution<Eigen::Index> pick(0, Eigen::Index(data.size()) - 1);
  rows.resize(request.pairs);
  for (Eigen::Index& r : rows) r = pick(rng);
  return rows;
}

}  // namespace

CriticsSample sample_critics(const std::string& run_dir, const CriticsRequest& request, const std::string& csv) {
  neural::LoadedRun run = neural::load_run(run_dir);
  const std::string data_path = request.data_path.empty() ? run.data_path : request.data_path;
  const neural::Dataset data = neural::read_dataset(data_path);
  if (data.observation_size() != run.agent->observation_size() || data.action_size() != run.agent->action_size())
    throw InputError(data_path, "", fmt::format("observations/actions have {}/{} dimensions, the run was trained on {}/{}",
                                                data.observation_size(), data.action_size(),
                                                run.agent->observation_size(), run.agent->action_size()));
  const std::vector<Eigen::Index> rows = chosen_rows(data, request);
  const int batch = run.config.batch_size;
  const int obs = data.observation_size();
  neural::FloatMatrix sa(obs + data.action_size(), batch), s(obs, batch);
  neural::FloatVector q_h(batch), q_r(batch), v_h(batch), v_r(batch);
  CriticsSample r;
  double qr_safe = 0, qr_unsafe = 0;
  write_file_atomically(csv, [&](std::ostream& out) {
    out << "q_h,q_r,cost,reward,v_h,v_r,index\n";
    for (std::size_t first = 0; first < rows.size(); first += std::size_t(batch)) {
      // The networks take whole batches; a last partial one is padded with the last row.
      const auto row = [&](int b) { return rows[std::min(first + std::size_t(b), rows.size() - 1)]; };
      for (int b = 0; b < batch; ++b) s.col(b) = data.observations.col(row(b));
      run.normalizer.apply(s);
      sa.topRows(obs) = s;
      for (int b = 0; b < batch; ++b) sa.col(b).tail(data.action_size()) = data.actions.col(row(b));
      run.agent->safety_value(sa, q_h);
      run.agent->reward_value(sa, q_r);
      run.agent->state_values(s, v_h, v_r);
      for (int b = 0; b < batch && first + b < rows.size(); ++b, ++r.pairs) {
        const Eigen::Index i = rows[first + b];
        fmt::print(out, "{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{}\n", q_h(b), q_r(b), data.costs(i), data.rewards(i),
                   v_h(b), v_r(b), i);
        r.unsafe_pairs += data.costs(i) > 0;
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
