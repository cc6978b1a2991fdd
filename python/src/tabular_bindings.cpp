// The exact engine from Python: models from files, gen: specs, CSR arrays or per-choice lists; solve
// with a built-in or a Python mixing function; the exact safe set; the theorem checks and the audit.
// Results hold the C++ vectors and hand them out as read-only numpy views.
#include "bindings.hpp"

#include "gdcbf/core/error_bound.hpp"
#include "gdcbf/core/indicator.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/core/psi.hpp"
#include "gdcbf/tabular/solve_settings.hpp"
#include "gdcbf/tabular/audit.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/tabular/load_model.hpp"
#include "gdcbf/tabular/model_builder.hpp"
#include "gdcbf/tabular/solve_pipeline.hpp"
#include "gdcbf/tabular/theorem_checks.hpp"

#include <fmt/format.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>

namespace gdcbf::python {
namespace {

using tabular::Index;
using tabular::Model;

// A model argument: a Model, or a path / gen: spec to load.
std::shared_ptr<const Model> model_of(const py::object& model) {
  if (py::isinstance<Model>(model)) return model.cast<std::shared_ptr<const Model>>();
  if (py::isinstance<py::str>(model)) {
    std::string spec = model.cast<std::string>();
    py::gil_scoped_release unlocked;
    return std::make_shared<const Model>(tabular::load_model(spec));
  }
  throw py::type_error("expected a gdcbf.Model, a file path or a gen: spec, not " + std::string(py::str(model.get_type())));
}

// A numpy argument as a vector of T, with the array's name and position in errors.
template <class T>
std::vector<T> vector_of(const py::handle& values, const char* name) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1)
    throw InputError("from_arrays", name, "expected a one-dimensional array of numbers");
  std::vector<T> out(std::size_t(a.size()));
  const double* data = a.data();
  for (std::size_t i = 0; i < out.size(); ++i) {
    if constexpr (std::is_integral_v<T>) {
      if (!(data[i] >= 0 && data[i] <= double(std::numeric_limits<T>::max()) && data[i] == std::floor(data[i])))
        throw InputError("from_arrays", fmt::format("{}[{}]", name, i), fmt::format("{} is not an index", data[i]));
    }
    out[i] = T(data[i]);
  }
  return out;
}

// CSR arrays: choice_begin (states + 1 offsets), transition_begin (choices + 1 offsets), successor and
// probability per transition; h, or cost from which h follows with the cost scale; reward optional.
Model model_from_arrays(const py::object& choice_begin, const py::object& transition_begin, const py::object& successor,
                        const py::object& probability, const py::object& h, const py::object& cost, const py::object& reward,
                        double gamma, double cost_scale, const std::string& name,
                        const std::optional<std::vector<std::string>>& action_names, const py::object& choice_action,
                        const std::optional<std::vector<std::string>>& state_names, const py::object& initial) {
  Model m;
  m.name = name;
  m.gamma = gamma;
  m.cost_scale = cost_scale;
  m.choice_begin = vector_of<Index>(choice_begin, "choice_begin");
  m.transition_begin = vector_of<Index>(transition_begin, "transition_begin");
  m.successor = vector_of<Index>(successor, "successor");
  m.probability = vector_of<double>(probability, "probability");
  if (m.choice_begin.empty() || m.transition_begin.empty())
    throw InputError("from_arrays", "choice_begin", "offset arrays need at least one entry (0)");
  const std::size_t states = m.choice_begin.size() - 1, choices = m.transition_begin.size() - 1;
  if (h.is_none() && cost.is_none()) throw InputError("from_arrays", "h", "give h or cost (h follows from cost)");
  m.cost = cost.is_none() ? std::vector<double>(choices, 0.0) : vector_of<double>(cost, "cost");
  m.reward = reward.is_none() ? std::vector<double>(choices, 0.0) : vector_of<double>(reward, "reward");
  if (m.cost.size() != choices)
    throw InputError("from_arrays", "cost", fmt::format("has {} entries for {} choices", m.cost.size(), choices));
  if (h.is_none()) {
    m.h.resize(choices);
    for (std::size_t c = 0; c < choices; ++c) m.h[c] = SafetyIndicator{cost_scale}(m.cost[c]);
  } else {
    m.h = vector_of<double>(h, "h");
  }
  if (action_names) {
    m.action_names = *action_names;
    m.choice_action = vector_of<Index>(choice_action, "choice_action");
  } else {
    m.action_names = {"a"};
    m.choice_action.assign(choices, 0);
  }
  if (state_names) m.state_names = *state_names;
  else
    for (std::size_t s = 0; s < states; ++s) m.state_names.push_back(std::to_string(s));
  m.initial = initial.is_none() ? std::vector<std::uint8_t>(states, 0) : vector_of<std::uint8_t>(initial, "initial");
  if (initial.is_none() && states > 0) m.initial[0] = 1;
  tabular::validate(m, "from_arrays");
  return m;
}

// Per-choice lists: states[s] is a list of choices, each a dict with "successors" (a list of (state,
// probability) pairs) and optionally "cost", "reward", "h" and "action".
Model model_from_lists(const py::list& states, double gamma, double cost_scale, const std::string& name) {
  tabular::ModelBuilder builder(name, gamma, cost_scale);
  for (std::size_t s = 0; s < states.size(); ++s) {
    builder.add_state(std::to_string(s), s == 0);
    const py::list choices = states[s].cast<py::list>();
    for (std::size_t c = 0; c < choices.size(); ++c) {
      const py::dict choice = choices[c].cast<py::dict>();
      const auto get = [&](const char* key, double fallback) {
        return choice.contains(key) ? choice[key].cast<double>() : fallback;
      };
      const std::string action = choice.contains("action") ? choice["action"].cast<std::string>() : tabular::unnamed_action(c);
      std::optional<double> h;
      if (choice.contains("h")) h = choice["h"].cast<double>();
      builder.add_choice(action, get("reward", 0.0), get("cost", 0.0), h);
      if (!choice.contains("successors"))
        throw InputError("from_lists", fmt::format("state {} choice {}", s, c), "has no \"successors\"");
      for (const py::handle pair : choice["successors"]) {
        const auto [next, p] = pair.cast<std::pair<std::int64_t, double>>();
        if (next < 0 || std::size_t(next) >= states.size())
          throw InputError("from_lists", fmt::format("state {} choice {}", s, c), fmt::format("successor {} is not a state", next));
        builder.add_successor(Index(next), p);
      }
    }
  }
  return builder.finish("from_lists");
}

// A mixing function written in Python: Psi(h, v) on floats, called with the interpreter's lock held
// (so value iteration runs on one thread), the function of a tabular::ScalarPsi whose contraction
// modulus is the user's claim (without one the error bound stays infinite). No exception may cross value iteration (its sweeps are OpenMP regions): the first one the function
// raises is kept as Python's pending error, every later call returns NaN without calling Python, and
// solve stops after the sweep and raises it.
struct PythonPsiFunction {
  py::function f;
  std::shared_ptr<bool> failed = std::make_shared<bool>(false);
  double operator()(double h, double v) const {
    if (*failed) return std::numeric_limits<double>::quiet_NaN();
    try {
      return f(h, v).cast<double>();
    } catch (py::error_already_set& e) {
      e.restore();
    } catch (const std::exception& e) {
      PyErr_SetString(PyExc_TypeError, fmt::format("psi(h, v) must return a number: {}", e.what()).c_str());
    }
    *failed = true;
    return std::numeric_limits<double>::quiet_NaN();
  }
};
struct SolveResult {
  tabular::Solution solution;
  std::string psi;
  double gamma = 0;
};

tabular::SolveOptions solve_options(const std::string& aggregate, double tau, double tol, std::size_t max_iter,
                                    const std::string& sweep, int threads) {
  tabular::SolveOptions o = tabular::make_solve_options({aggregate, tau, tol, max_iter, sweep, threads});
  // Ctrl-C in Python: stop after the sweep, like the command line's SIGINT.
  o.on_sweep = [](std::size_t, double) {
    py::gil_scoped_acquire locked;
    return PyErr_CheckSignals() == 0;
  };
  return o;
}

std::shared_ptr<SolveResult> solve(const py::object& model_argument, const py::object& psi, std::optional<double> gamma_argument,
                                   const std::string& aggregate, double tau, double tol, std::size_t max_iter,
                                   const std::string& sweep, int threads, const std::optional<std::vector<double>>& q0,
                                   const std::string& psi_name, std::optional<double> modulus) {
  const std::shared_ptr<const Model> model = model_of(model_argument);
  const double gamma = gamma_argument.value_or(model->gamma);
  if (!(gamma > 0 && gamma <= 1)) throw InputError("solve", "gamma", fmt::format("{} is not in (0, 1]", gamma));
  tabular::SolveOptions options = solve_options(aggregate, tau, tol, max_iter, sweep, threads);
  auto result = std::make_shared<SolveResult>();
  result->gamma = gamma;
  if (py::isinstance<py::str>(psi)) {
    const auto kind = parse_psi_kind(psi.cast<std::string>());
    if (!kind)
      throw InputError("solve", "psi", fmt::format("'{}' is not one of {} or a callable", psi.cast<std::string>(), psi_spellings()));
    tabular::PipelineOptions pipeline;
    pipeline.q0 = q0;
    result->psi = std::string(to_string(*kind));
    py::gil_scoped_release unlocked;
    result->solution = tabular::solve_model(*model, make_builtin_psi(*kind, gamma), pipeline, options).solution;
  } else if (PyCallable_Check(psi.ptr())) {
    PythonPsiFunction f{psi.cast<py::function>()};
    const std::shared_ptr<bool> failed = f.failed;
    const tabular::ScalarPsi user{psi_name, gamma, modulus.value_or(1.0), f};
    options.threads = 1;  // the interpreter runs one call at a time
    options.q0 = q0;
    options.on_sweep = [failed](std::size_t, double) { return !*failed && PyErr_CheckSignals() == 0; };
    result->psi = psi_name;
    result->solution = tabular::solve(*model, user, options);  // the lock stays held: user calls Python
    if (*failed) throw py::error_already_set();
  } else {
    throw py::type_error(fmt::format("psi: expected a name ({}) or a callable psi(h, v)", psi_spellings()));
  }
  if (result->solution.interrupted && PyErr_Occurred()) throw py::error_already_set();
  return result;
}

py::dict check_to_dict(const tabular::Check& c) {
  py::dict d;
  d["id"] = c.id;
  d["paper"] = std::string(tabular::statement(c.id).paper);
  d["statement"] = std::string(tabular::statement(c.id).text);
  d["psi"] = c.psi;
  d["gamma"] = c.gamma;
  d["verdict"] = std::string(tabular::to_string(c.verdict));
  d["value"] = c.value;
  d["measure"] = c.measure;
  d["witness"] = c.witness;
  d["condition"] = c.condition ? py::cast(*c.condition) : py::none();
  d["condition_text"] = c.condition_text;
  d["condition_ratio"] = c.condition_ratio;
  return d;
}

std::vector<PsiKind> psi_kinds(const std::vector<std::string>& names) {
  std::vector<PsiKind> kinds;
  for (const auto& n : names) {
    const auto kind = parse_psi_kind(n);
    if (!kind) throw InputError("verify", "psis", fmt::format("'{}' is not one of {}", n, psi_spellings()));
    kinds.push_back(*kind);
  }
  return kinds;
}

}  // namespace

void bind_tabular(py::module_& m) {
  py::class_<Model, std::shared_ptr<Model>>(m, "Model", R"(A finite stochastic MDP in compact (CSR) form.

States own a contiguous run of choices (choice_begin), choices a run of transitions
(transition_begin) to successor with probability. Array properties are read-only numpy views of the
model's own memory.)")
      .def_readonly("name", &Model::name)
      .def_readonly("gamma", &Model::gamma)
      .def_readonly("cost_scale", &Model::cost_scale)
      .def_property_readonly("num_states", &Model::num_states)
      .def_property_readonly("num_choices", &Model::num_choices)
      .def_property_readonly("num_transitions", &Model::num_transitions)
      .def_property_readonly("state_names", [](const Model& m) { return m.state_names.to_vector(); })
      .def_readonly("action_names", &Model::action_names)
      .def_property_readonly("choice_begin", [](py::object self) { return view_of(self.cast<const Model&>().choice_begin, self); })
      .def_property_readonly("transition_begin", [](py::object self) { return view_of(self.cast<const Model&>().transition_begin, self); })
      .def_property_readonly("successor", [](py::object self) { return view_of(self.cast<const Model&>().successor, self); })
      .def_property_readonly("probability", [](py::object self) { return view_of(self.cast<const Model&>().probability, self); })
      .def_property_readonly("h", [](py::object self) { return view_of(self.cast<const Model&>().h, self); })
      .def_property_readonly("cost", [](py::object self) { return view_of(self.cast<const Model&>().cost, self); })
      .def_property_readonly("reward", [](py::object self) { return view_of(self.cast<const Model&>().reward, self); })
      .def_property_readonly("choice_action", [](py::object self) { return view_of(self.cast<const Model&>().choice_action, self); })
      .def_property_readonly("initial", [](py::object self) { return view_of(self.cast<const Model&>().initial, self); })
      .def_property_readonly(
          "position",
          [](py::object self) {
            const auto& p = self.cast<const Model&>().position;
            py::array_t<float> a({py::ssize_t(p.size()), py::ssize_t(2)}, {py::ssize_t(sizeof(p[0])), py::ssize_t(sizeof(float))},
                                 p.empty() ? nullptr : p.front().data(), self);
            py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
            return a;
          },
          "Drawing positions (column, row) per state, (0, 2) when the model has no layout (gridworlds have one)")
      .def_static("from_arrays", &model_from_arrays, py::arg("choice_begin"), py::arg("transition_begin"), py::arg("successor"),
                  py::arg("probability"), py::kw_only(), py::arg("h") = py::none(), py::arg("cost") = py::none(),
                  py::arg("reward") = py::none(), py::arg("gamma") = 0.99, py::arg("cost_scale") = 1.0,
                  py::arg("name") = "model", py::arg("action_names") = py::none(), py::arg("choice_action") = py::none(),
                  py::arg("state_names") = py::none(), py::arg("initial") = py::none(),
                  "A model from CSR arrays (copied); h, or cost from which h follows with cost_scale.")
      .def_static("from_lists", &model_from_lists, py::arg("states"), py::kw_only(), py::arg("gamma") = 0.99,
                  py::arg("cost_scale") = 1.0, py::arg("name") = "model",
                  "A model from per-state lists of choices: dicts with 'successors' [(state, p), ...] and optionally "
                  "'cost', 'reward', 'h', 'action'.")
      .def("__repr__", [](const Model& model) {
        return fmt::format("<gdcbf.Model '{}': {} states, {} choices, {} transitions, gamma {}>", model.name, model.num_states(),
                           model.num_choices(), model.num_transitions(), model.gamma);
      });

  m.def(
      "load",
      [](const std::string& spec, const std::string& unsafe_label) {
        py::gil_scoped_release unlocked;
        return std::make_shared<Model>(tabular::load_model(spec, {unsafe_label}));
      },
      py::arg("spec"), py::arg("unsafe_label") = "",
      "A model from a file (gdcbf-mdp/1 .json, .map, PRISM .tra, Storm .drn) or a gen: spec.");

  py::class_<SolveResult, std::shared_ptr<SolveResult>>(m, "Solution", R"(Value iteration of the safety operator to its fixed point.

q (per choice, in the model's order) and v (per state) are read-only numpy views of the result's own
memory. |q - Q*| <= error_bound for every choice; a verdict is certain where |q| > error_bound.)")
      .def_property_readonly("q", [](py::object self) { return view_of(self.cast<const SolveResult&>().solution.q, self); })
      .def_property_readonly("v", [](py::object self) { return view_of(self.cast<const SolveResult&>().solution.v, self); })
      .def_property_readonly("safe", [](const SolveResult& r) {
        py::array_t<bool> a(py::ssize_t(r.solution.q.size()));
        auto out = a.mutable_unchecked<1>();
        for (std::size_t c = 0; c < r.solution.q.size(); ++c) out(py::ssize_t(c)) = r.solution.q[c] <= 0;
        return a;
      }, "Per choice: q <= 0 (the pair is in the learnt safe set)")
      .def_property_readonly("certain", [](const SolveResult& r) {
        py::array_t<bool> a(py::ssize_t(r.solution.q.size()));
        auto out = a.mutable_unchecked<1>();
        for (std::size_t c = 0; c < r.solution.q.size(); ++c)
          out(py::ssize_t(c)) = verdict_certain(r.solution.q[c], r.solution.error_bound);
        return a;
      }, "Per choice: |q| > error_bound, so the sign of q is the sign of Q*")
      .def_property_readonly("error_bound", [](const SolveResult& r) { return r.solution.error_bound; })
      .def_property_readonly("iterations", [](const SolveResult& r) { return r.solution.iterations; })
      .def_property_readonly("residual", [](const SolveResult& r) { return r.solution.residual; })
      .def_property_readonly("converged", [](const SolveResult& r) { return r.solution.converged; })
      .def_property_readonly("interrupted", [](const SolveResult& r) { return r.solution.interrupted; })
      .def_readonly("psi", &SolveResult::psi)
      .def_readonly("gamma", &SolveResult::gamma)
      .def("__repr__", [](const SolveResult& r) {
        return fmt::format("<gdcbf.Solution psi {} gamma {}: {} after {} sweeps, error bound {:.3g}>", r.psi, r.gamma,
                           r.solution.converged ? "converged" : "not converged", r.solution.iterations, r.solution.error_bound);
      });

  m.attr("psi_names") = builtin_psi_names();  // the built-ins, from core/psi.hpp
  m.def("solve", &solve, py::arg("model"), py::kw_only(), py::arg("psi") = "smooth", py::arg("gamma") = py::none(),
        py::arg("aggregate") = "max", py::arg("tau") = 0.9, py::arg("tol") = 1e-10, py::arg("max_iter") = 100000,
        py::arg("sweep") = "jacobi", py::arg("threads") = 0, py::arg("q0") = py::none(), py::arg("psi_name") = "user",
        py::arg("modulus") = py::none(),
        R"(Iterate B Q(s,a) = Psi(h(s,a), max_{s'} min_{a'} Q(s',a')) from Q0 = h (or q0) to its fixed point.

model: a gdcbf.Model, a file path or a gen: spec. psi: 'maximum', 'smooth', 'additive', or a callable
psi(h, v) -> float (called once per choice and sweep from one thread: slow; give `modulus`, its
Lipschitz constant in v, for a finite error bound). gamma: default the model's. aggregate: 'max'
(Eq. 7) or 'expectile'/'quantile' at level tau (Eq. 11). Ctrl-C stops after the current sweep.)");

  py::class_<tabular::ExactSafeSet>(m, "ExactSafeSet", "The greatest invariant safe set by graph search (no iteration).")
      .def_property_readonly("safe_choice", [](py::object self) { return view_of(self.cast<const tabular::ExactSafeSet&>().safe_choice, self); })
      .def_property_readonly("safe_state", [](py::object self) { return view_of(self.cast<const tabular::ExactSafeSet&>().safe_state, self); })
      .def_property_readonly("choice_steps", [](py::object self) { return view_of(self.cast<const tabular::ExactSafeSet&>().choice_steps, self); })
      .def_property_readonly("state_steps", [](py::object self) { return view_of(self.cast<const tabular::ExactSafeSet&>().state_steps, self); })
      .def_readonly("num_safe_choices", &tabular::ExactSafeSet::num_safe_choices)
      .def_readonly("num_safe_states", &tabular::ExactSafeSet::num_safe_states)
      .def_readonly_static("never", &tabular::ExactSafeSet::never);
  m.def(
      "exact_safe_set",
      [](const py::object& model) {
        const std::shared_ptr<const Model> loaded = model_of(model);
        py::gil_scoped_release unlocked;
        return tabular::compute_exact_safe_set(*loaded);
      },
      py::arg("model"),
      "The exact safe set: per choice and state, 1 if safety can be kept for ever, and the steps to an unavoidable "
      "violation otherwise (ExactSafeSet.never where safe).");

  m.def(
      "verify",
      [](const py::object& model, const std::vector<std::string>& psis, const std::vector<double>& gammas, std::uint64_t seed,
         bool public_code, const py::object& psi, std::optional<double> gamma, std::optional<double> modulus,
         const std::string& psi_name) {
        const std::shared_ptr<const Model> loaded = model_of(model);
        tabular::VerifyOptions options;
        options.psis = psi_kinds(psis);
        options.gammas = gammas;
        options.seed = seed;
        options.public_code = public_code;
        std::vector<tabular::Check> checks;
        if (psi.is_none()) {
          py::gil_scoped_release unlocked;
          checks = tabular::verify_model(*loaded, options);
        } else {
          if (!PyCallable_Check(psi.ptr())) throw py::type_error("psi: expected a callable psi(h, v)");
          PythonPsiFunction f{psi.cast<py::function>()};
          const std::shared_ptr<bool> failed = f.failed;
          const tabular::ScalarPsi user{psi_name, gamma.value_or(loaded->gamma), modulus.value_or(1.0), f};
          checks = tabular::verify_psi(*loaded, user, options);  // the lock stays held: user calls Python
          if (*failed) throw py::error_already_set();
        }
        py::list out;
        for (const auto& c : checks) out.append(check_to_dict(c));
        return out;
      },
      py::arg("model"), py::kw_only(), py::arg("psis") = builtin_psi_names(),
      py::arg("gammas") = std::vector<double>{}, py::arg("seed") = 1, py::arg("public_code") = false,
      py::arg("psi") = py::none(), py::arg("gamma") = py::none(), py::arg("modulus") = py::none(), py::arg("psi_name") = "user",
      R"(The paper's statements checked on one model (gdcbf verify): one dict per statement and mixing function.

With psi=callable psi(h, v), the statements are measured for that mixing function alone (at gamma,
default the model's; `modulus` its claimed Lipschitz constant in v): whether it is a gamma-contraction,
monotone, whether its fixed point gives the exact safe set, and so on. The conditions derived for the
built-ins are not evaluated, and A.4's closed forms (h1-h3) do not apply.)");

  m.def(
      "audit",
      [](std::size_t cases, std::uint64_t seed, int threads) {
        tabular::AuditOptions options;
        options.cases = cases;
        options.seed = seed;
        options.threads = threads;
        options.progress = [](std::size_t, std::size_t) {
          py::gil_scoped_acquire locked;
          return PyErr_CheckSignals() == 0;
        };
        tabular::AuditResult r;
        {
          py::gil_scoped_release unlocked;
          r = tabular::run_audit(options);
        }
        if (PyErr_Occurred()) throw py::error_already_set();
        py::list cells;
        for (const auto& c : r.cells) {
          py::dict d;
          d["id"] = c.id;
          d["psi"] = c.psi;
          d["holds"] = c.holds;
          d["fails"] = c.fails;
          d["not_applicable"] = c.not_applicable;
          d["undecided"] = c.undecided;
          d["smallest_counterexample"] = c.smallest ? py::cast(c.smallest->spec) : py::none();
          d["smallest_check"] = c.smallest_check ? py::object(check_to_dict(*c.smallest_check)) : py::none();
          cells.append(d);
        }
        py::dict out;
        out["cases"] = r.cases;
        out["completed"] = r.completed;
        out["interrupted"] = r.interrupted;
        out["families"] = r.families;
        out["cells"] = cells;
        out["seconds"] = r.seconds;
        return out;
      },
      py::arg("cases") = 5000, py::kw_only(), py::arg("seed") = 1, py::arg("threads") = 0,
      "The theorem audit over generated models (gdcbf audit): per statement and mixing function, the tallies and the "
      "smallest counterexample.");
}

}  // namespace gdcbf::python
