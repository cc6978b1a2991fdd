// The trainer from Python: datasets as DSRL-style dicts of numpy arrays (or HDF5 paths), training with
// a progress callback and a clean stop on Ctrl-C, and a run's policy and critics on numpy batches.
#include "bindings.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/core/text_file.hpp"
#include "gdcbf/envs/task.hpp"
#include "gdcbf/experiments/collect.hpp"
#include "gdcbf/neural/agent_config.hpp"
#include "gdcbf/neural/dataset.hpp"
#include "gdcbf/neural/policy.hpp"
#include "gdcbf/neural/run_settings.hpp"
#include "gdcbf/neural/trainer.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/stl.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

namespace gdcbf::python {
namespace {

using neural::FloatMatrix;
using neural::FloatVector;

constexpr const char* dataset_keys[] = {"observations", "next_observations", "actions", "rewards", "costs", "terminals", "timeouts"};

// A (rows, columns) array of the dict as a float matrix of columns x rows (one column per transition).
FloatMatrix matrix_of(const py::dict& d, const char* key, const std::string& source) {
  if (!d.contains(key)) throw InputError(source, key, "missing from the dataset");
  const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(d[key]);
  if (!a || (a.ndim() != 1 && a.ndim() != 2)) throw InputError(source, key, "expected an array of rank 1 or 2");
  const py::ssize_t rows = a.shape(0), cols = a.ndim() == 2 ? a.shape(1) : 1;
  FloatMatrix m(cols, rows);
  std::copy(a.data(), a.data() + rows * cols, m.data());  // row-major (rows, cols) is column-major (cols, rows)
  return m;
}

std::vector<std::uint8_t> flags_of(const py::dict& d, const char* key, const std::string& source) {
  const FloatMatrix m = matrix_of(d, key, source);
  if (m.rows() != 1) throw InputError(source, key, "expected a vector");
  std::vector<std::uint8_t> out(std::size_t(m.cols()));
  for (Eigen::Index i = 0; i < m.cols(); ++i) {
    if (m(0, i) != 0 && m(0, i) != 1) throw InputError(source, fmt::format("{}[{}]", key, i), fmt::format("{} is not 0 or 1", m(0, i)));
    out[std::size_t(i)] = std::uint8_t(m(0, i));
  }
  return out;
}

// The dict that DSRL's env.get_dataset() returns (observations, next_observations, actions, rewards,
// costs, terminals, timeouts; rows are transitions; optionally constraints), checked like a file.
neural::Dataset dataset_from_dict(const py::dict& d) {
  const std::string source = "dataset dict";
  neural::Dataset data;
  data.source = source;
  data.observations = matrix_of(d, "observations", source);
  data.next_observations = matrix_of(d, "next_observations", source);
  data.actions = matrix_of(d, "actions", source);
  const FloatMatrix rewards = matrix_of(d, "rewards", source), costs = matrix_of(d, "costs", source);
  if (rewards.rows() != 1) throw InputError(source, "rewards", "expected a vector");
  if (costs.rows() != 1) throw InputError(source, "costs", "expected a vector");
  data.rewards = rewards.row(0).transpose();
  data.costs = costs.row(0).transpose();
  if (d.contains("constraints")) {
    const FloatMatrix constraints = matrix_of(d, "constraints", source);
    if (constraints.rows() != 1) throw InputError(source, "constraints", "expected a vector");
    data.constraints = constraints.row(0).transpose();
  }
  data.terminals = flags_of(d, "terminals", source);
  data.timeouts = flags_of(d, "timeouts", source);
  if (d.contains("attributes"))
    for (const auto& [k, v] : d["attributes"].cast<py::dict>()) data.attributes[py::str(k)] = py::str(v);
  neural::validate(data);
  return data;
}

py::dict dict_of(const neural::Dataset& data) {
  const auto rows_of = [](const FloatMatrix& m) {
    py::array_t<float> a({py::ssize_t(m.cols()), py::ssize_t(m.rows())});
    std::copy(m.data(), m.data() + m.size(), a.mutable_data());
    return a;
  };
  const auto vector_of = [](const FloatVector& v) {
    py::array_t<float> a(py::ssize_t(v.size()));
    std::copy(v.data(), v.data() + v.size(), a.mutable_data());
    return a;
  };
  py::dict d;
  d["observations"] = rows_of(data.observations);
  d["next_observations"] = rows_of(data.next_observations);
  d["actions"] = rows_of(data.actions);
  d["rewards"] = vector_of(data.rewards);
  d["costs"] = vector_of(data.costs);
  if (data.constraints.size() > 0) d["constraints"] = vector_of(data.constraints);
  d["terminals"] = copy_of(data.terminals);
  d["timeouts"] = copy_of(data.timeouts);
  py::dict attributes;
  for (const auto& [k, v] : data.attributes) attributes[py::str(k)] = v;
  d["attributes"] = attributes;
  return d;
}

// A config value from Python as the text the command line would give.
std::string option_text(const py::handle& value) {
  if (value.is_none()) return "nan";  // config.json's null: a setting left to the data (r_min)
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    std::vector<std::string> items;
    for (const py::handle item : value) items.push_back(py::str(item));
    return fmt::format("{}", fmt::join(items, ","));
  }
  return py::str(value);
}

// A trained run: its policy and critics on numpy batches.
class Run {
 public:
  explicit Run(const std::string& run_dir) : run_dir_(run_dir), policy_(run_dir), loaded_(neural::load_run(run_dir, batch)) {}

  // Observations (n, obs) or (obs,); the run's evaluation rule or another one; seeded action sampling.
  py::array_t<float> act(const py::array_t<float, py::array::c_style | py::array::forcecast>& obs, const std::string& rule,
                         std::uint64_t seed) {
    const FloatMatrix s = batch_of(obs, policy_.observation_size(), "observations");
    const neural::ActionRule r = rule.empty() ? policy_.config().action_rule : neural::parse_action_rule(rule);
    std::mt19937_64 rng(seed);
    FloatMatrix actions(policy_.action_size(), s.cols());
    {
      py::gil_scoped_release unlocked;
      for (Eigen::Index i = 0; i < s.cols(); ++i) actions.col(i) = policy_.act(s.col(i), r, rng);
    }
    return shaped_like(obs, actions);
  }

  // Q_h or Q_r of (observation, action) pairs, the ensemble's max as the trained run computes it.
  py::array_t<float> critic(const py::array_t<float, py::array::c_style | py::array::forcecast>& obs,
                            const py::array_t<float, py::array::c_style | py::array::forcecast>& act, bool safety) {
    const FloatMatrix s = batch_of(obs, policy_.observation_size(), "observations");
    const FloatMatrix a = batch_of(act, policy_.action_size(), "actions");
    if (s.cols() != a.cols())
      throw InputError("critics", "actions", fmt::format("{} actions for {} observations", a.cols(), s.cols()));
    FloatVector out(s.cols());
    {
      py::gil_scoped_release unlocked;
      for (Eigen::Index first = 0; first < s.cols(); first += batch) {
        const Eigen::Index n = std::min<Eigen::Index>(batch, s.cols() - first);
        FloatMatrix sa(s.rows() + a.rows(), n);
        sa.topRows(s.rows()) = s.middleCols(first, n);
        if (loaded_.normalizer.enabled()) loaded_.normalizer.apply(sa.topRows(s.rows()));
        sa.bottomRows(a.rows()) = a.middleCols(first, n);
        FloatVector q(n);
        if (safety) loaded_.agent->safety_value(sa, q);
        else loaded_.agent->reward_value(sa, q);
        out.segment(first, n) = q;
      }
    }
    py::array_t<float> result(py::ssize_t(out.size()));
    std::copy(out.data(), out.data() + out.size(), result.mutable_data());
    return result;
  }

  const std::string& run_dir() const { return run_dir_; }
  std::int64_t steps() const { return loaded_.agent->steps(); }
  std::string config_json() const { return neural::config_to_json(loaded_.config); }
  int observation_size() const { return policy_.observation_size(); }
  int action_size() const { return policy_.action_size(); }

 private:
  static constexpr int batch = 1024;

  static FloatMatrix batch_of(const py::array_t<float, py::array::c_style | py::array::forcecast>& a, int width, const char* what) {
    const bool single = a.ndim() == 1;
    if ((a.ndim() != 1 && a.ndim() != 2) || a.shape(a.ndim() - 1) != width)
      throw InputError("run", what, fmt::format("expected shape (n, {}) or ({},), got an array of rank {} with {} columns", width, width,
                                                a.ndim(), a.ndim() > 0 ? a.shape(a.ndim() - 1) : 0));
    const py::ssize_t n = single ? 1 : a.shape(0);
    FloatMatrix m(width, n);
    std::copy(a.data(), a.data() + n * width, m.data());
    for (Eigen::Index i = 0; i < m.size(); ++i)
      if (!std::isfinite(m.data()[i])) throw InputError("run", fmt::format("{}[{}]", what, i / width), "not a finite number");
    return m;
  }
  static py::array_t<float> shaped_like(const py::array& input, const FloatMatrix& columns) {
    py::array_t<float> out = input.ndim() == 1 ? py::array_t<float>(py::ssize_t(columns.rows()))
                                               : py::array_t<float>({py::ssize_t(columns.cols()), py::ssize_t(columns.rows())});
    std::copy(columns.data(), columns.data() + columns.size(), out.mutable_data());
    return out;
  }

  std::string run_dir_;
  neural::Policy policy_;
  neural::LoadedRun loaded_;
};

// The settings in the program's order (neural::make_config): the preset, the method, a record (a run's
// config.json as a path or a dict; a TOML or INI path), then the keywords.
neural::RunSettings train_settings(const py::object& dataset, const std::string& preset, const std::optional<std::string>& method,
                                   const py::object& config, const std::vector<std::pair<std::string, std::string>>& keywords) {
  neural::SettingsSources sources;
  sources.preset = preset;
  sources.method = method.value_or("");
  const py::object path_type = py::module_::import("pathlib").attr("Path");
  if (py::isinstance<py::dict>(config)) {
    sources.record = py::module_::import("json").attr("dumps")(config).cast<std::string>();
    sources.record_name = "config";
  } else if (py::isinstance<py::str>(config) || py::isinstance(config, path_type)) {
    const std::string path = py::str(config);
    if (path.ends_with(".toml") || path.ends_with(".ini")) {
      sources.file = neural::read_settings_text(read_text_file(path), path.ends_with(".ini"), path);
      sources.file_name = path;
    } else {
      sources.record = read_text_file(path);
      sources.record_name = path;
    }
  } else if (!config.is_none()) {
    throw py::type_error("config: expected a run's config.json (a path or a dict), or a TOML or INI path");
  }
  sources.overrides = keywords;
  if (py::isinstance<py::str>(dataset) || py::isinstance(dataset, path_type))
    sources.overrides.emplace_back("data", py::str(dataset));
  try {
    return neural::make_config(sources);
  } catch (const neural::SettingsError& e) {
    using Source = neural::SettingsError::Source;
    const std::string where = e.source == Source::record ? sources.record_name : e.source == Source::file ? sources.file_name : "train";
    throw InputError(where, e.source == Source::range ? "" : e.key, e.source == Source::range ? e.what() : e.problem);
  }
}

// A line every `every` seconds on stderr: what gdcbf.train shows unless given its own progress.
struct PrintedProgress {
  std::chrono::steady_clock::time_point began = std::chrono::steady_clock::now();
  std::int64_t first = -1;
  void operator()(std::int64_t step, std::int64_t total) {
    if (first < 0) first = step - 1;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    const double rate = double(step - first) / std::max(elapsed, 1e-9);
    py::print(fmt::format("train: {}/{} steps, {:.0f} steps/s, ETA {:.0f} s", step, total, rate,
                          double(total - step) / std::max(rate, 1e-9)),
              py::arg("file") = py::module_::import("sys").attr("stderr"), py::arg("flush") = true);
  }
};

std::shared_ptr<Run> train(const py::object& dataset, const std::string& out, const std::string& preset,
                           const std::optional<std::string>& method, const py::object& config, std::optional<std::int64_t> steps,
                           std::optional<std::int64_t> metrics_every, std::optional<std::int64_t> checkpoint_every, int threads,
                           bool resume, const py::object& progress, double progress_every, const py::kwargs& settings) {
  std::vector<std::pair<std::string, std::string>> keywords;
  for (const auto& [key, value] : {std::pair{"steps", steps}, std::pair{"metrics_every", metrics_every},
                                   std::pair{"checkpoint_every", checkpoint_every}})
    if (value) keywords.emplace_back(key, std::to_string(*value));
  for (const auto& [key, value] : settings) keywords.emplace_back(py::str(key), option_text(value));
  const neural::RunSettings chosen = train_settings(dataset, preset, method, config, keywords);
  neural::TrainOptions o = neural::train_options(chosen);
  o.run_dir = out;
  o.threads = threads;
  o.resume = resume;
  neural::check_train_options(o);
  if (py::isinstance<py::dict>(dataset)) {
    // The run keeps its data beside it, so that it resumes and evaluates like any other run.
    const neural::Dataset data = dataset_from_dict(dataset.cast<py::dict>());
    std::filesystem::create_directories(out);
    o.data_path = (std::filesystem::path(out) / "dataset.h5").string();
    if (!resume) neural::write_dataset(data, o.data_path);
  } else if (o.data_path.empty() && !(dataset.is_none() && resume)) {
    throw py::type_error("dataset: expected a dict of numpy arrays (DSRL's layout) or an HDF5 path");
  }
  if (resume && dataset.is_none()) o.data_path.clear();  // the checkpoint's
  const bool print_progress = py::isinstance<py::bool_>(progress) && progress.cast<bool>();
  if (!print_progress && !progress.is_none() && !py::isinstance<py::bool_>(progress) && !PyCallable_Check(progress.ptr()))
    throw py::type_error("progress: expected True (print), False or None (quiet), or a callable progress(step, total)");
  PrintedProgress printer;
  // Python runs in this thread only now and then: the callback every `progress_every` seconds, and a
  // look for Ctrl-C at the same moments, which stops the run with a checkpoint.
  bool interrupted_by_signal = false;
  auto last = std::chrono::steady_clock::now();
  o.on_step = [&](std::int64_t step, std::int64_t total) {
    const auto now = std::chrono::steady_clock::now();
    if (step < total && std::chrono::duration<double>(now - last).count() < progress_every) return true;
    last = now;
    py::gil_scoped_acquire locked;
    if (PyErr_CheckSignals() != 0) {
      interrupted_by_signal = true;
      return false;
    }
    if (print_progress) {
      printer(step, total);
    } else if (PyCallable_Check(progress.ptr())) {
      const py::object keep_going = progress(step, total);
      if (!keep_going.is_none() && !keep_going.cast<bool>()) return false;
    }
    return true;
  };
  {
    py::gil_scoped_release unlocked;
    neural::train(o);
  }
  if (interrupted_by_signal) throw py::error_already_set();  // KeyboardInterrupt, after the checkpoint
  return std::make_shared<Run>(out);
}

}  // namespace

void bind_neural(py::module_& m) {
  py::class_<Run, std::shared_ptr<Run>>(m, "Run", "A trained run: its policy and critics on numpy batches.")
      .def(py::init<const std::string&>(), py::arg("run_dir"))
      .def("act", &Run::act, py::arg("observations"), py::kw_only(), py::arg("rule") = "", py::arg("seed") = 0,
           "Actions for raw observations (n, obs) or (obs,): the run's evaluation rule, or 'argmin-qh', 'mean', "
           "'safest-then-best'.")
      .def("q_h", [](Run& r, const py::array_t<float, py::array::c_style | py::array::forcecast>& obs,
                     const py::array_t<float, py::array::c_style | py::array::forcecast>& act) { return r.critic(obs, act, true); },
           py::arg("observations"), py::arg("actions"), "Q_h of the pairs (the ensemble's max); the safe set is Q_h <= 0.")
      .def("q_r", [](Run& r, const py::array_t<float, py::array::c_style | py::array::forcecast>& obs,
                     const py::array_t<float, py::array::c_style | py::array::forcecast>& act) { return r.critic(obs, act, false); },
           py::arg("observations"), py::arg("actions"), "Q_r of the pairs.")
      .def_property_readonly("run_dir", &Run::run_dir)
      .def_property_readonly("steps", &Run::steps)
      .def_property_readonly("config_json", &Run::config_json)
      .def_property_readonly("observation_size", &Run::observation_size)
      .def_property_readonly("action_size", &Run::action_size);

  m.def("load_run", [](const std::string& run_dir) { return std::make_shared<Run>(run_dir); }, py::arg("run_dir"),
        "An existing run directory of gdcbf train.");
  m.def("train", &train, py::arg("dataset"), py::arg("out"), py::kw_only(), py::arg("preset") = "recommended",
        py::arg("method") = py::none(), py::arg("config") = py::none(), py::arg("steps") = py::none(),
        py::arg("metrics_every") = py::none(), py::arg("checkpoint_every") = py::none(), py::arg("threads") = 1,
        py::arg("resume") = false, py::arg("progress") = true, py::arg("progress_every") = 10.0,
        R"(Train a run (gdcbf train) into the directory `out` and return it.

dataset: a DSRL-style dict of numpy arrays (rows are transitions; written to out/dataset.h5) or an
HDF5 path. The settings combine as gdcbf train combines them (one library call): the preset
(recommended, paper, code), the method (gdcbf-smooth, iql, bc-safe, ...), config (a run's
config.json as a path or a dict, or a TOML or INI path), then the keywords: steps, metrics_every,
checkpoint_every (default 5e5, 1000, 5e4) and any config field as gdcbf train's options spell it with
'_' (psi='smooth', hidden=[64, 64], normalize_observations=True). A run's config.json as keywords,
gdcbf.train(data, out, **json.load(open("run/config.json"))), trains the same run again.
progress: True prints a line every progress_every seconds to stderr; a callable progress(step, total)
is called as often instead (returning False stops the run with a checkpoint); False or None: quiet.
Ctrl-C stops it with a checkpoint and raises KeyboardInterrupt; resume=True continues.)");
  m.def("read_dataset", [](const std::string& path) { return dict_of(neural::read_dataset(path)); }, py::arg("path"),
        "A dataset file in the DSRL HDF5 layout as a dict of numpy arrays.");
  m.def("write_dataset", [](const py::dict& d, const std::string& path) { neural::write_dataset(dataset_from_dict(d), path); },
        py::arg("dataset"), py::arg("path"), "Write a DSRL-style dict as an HDF5 dataset (atomically).");
  m.def(
      "collect",
      [](const std::string& task, std::size_t episodes, std::uint64_t seed, int threads, const std::string& mix) {
        experiments::CollectOptions o;
        o.task = task;
        o.episodes = episodes;
        o.seed = seed;
        o.threads = threads;
        try {
          envs::make_task(task);
          o.mix = experiments::parse_behaviour_mix(mix, experiments::default_behaviour_mix(task));
        } catch (const std::invalid_argument& e) {
          throw InputError(mix.empty() ? task : "mix", "", e.what());
        }
        neural::Dataset data;
        {
          py::gil_scoped_release unlocked;
          data = experiments::collect(o);
        }
        return dict_of(data);
      },
      py::arg("task"), py::kw_only(), py::arg("episodes") = 100, py::arg("seed") = 0, py::arg("threads") = 1,
      py::arg("mix") = "",
      "Episodes of a built-in task's behaviour policies (gdcbf collect) as a DSRL-style dict.");
}

}  // namespace gdcbf::python
