// gdcbf.certify: gdcbf certify's library call (experiments/certify_run.hpp) from Python, the verdicts
// per cell of the (p, v) plane as numpy arrays beside the summary the command prints.
#include "bindings.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/experiments/certification_output.hpp"
#include "gdcbf/experiments/certify_run.hpp"

#include <fmt/core.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>

namespace gdcbf::python {

namespace {

py::dict certify(const py::object& run, const std::string& task, std::pair<unsigned, unsigned> cells, const std::string& phase,
                 int arcs, int split, int refine, int horizon, int subdivide, int branches, const std::string& bounds, double tie_margin, int threads,
                 bool progress) {
  const std::string run_dir = py::isinstance<py::str>(run) ? run.cast<std::string>() : run.attr("run_dir").cast<std::string>();
  if (phase != "tracked" && phase != "any") throw InputError("phase", phase, "expected tracked or any");
  if (bounds != "linear" && bounds != "interval") throw InputError("bounds", bounds, "expected linear or interval");
  experiments::check_certification_grid(cells.first, cells.second, "cells", fmt::format("{}x{}", cells.first, cells.second));
  bool interrupted_by_signal = false;
  experiments::RunCertification c;
  try {
    c = experiments::certify_run(
        run_dir, {.task = task,
                  .grid = {cells.first, cells.second, arcs, phase == "tracked"},
                  .options = {.split = split, .threads = threads, .refine = refine, .horizon = horizon, .subdivide = subdivide, .branches = branches,
                              .bounds = bounds == "interval" ? neural::BoundMethod::interval : neural::BoundMethod::linear,
                              .tie_margin = tie_margin,
                              .progress = [&](std::string_view stage, std::size_t done, std::size_t total) {
                                // Ctrl-C in the interpreter stops the certification (nothing is certified).
                                if (PyErr_CheckSignals() != 0) return !(interrupted_by_signal = true);
                                if (progress && (done == total || done % 65536 == 0))
                                  py::print(py::str("certify: {} {}/{}").format(std::string(stage), done, total));
                                return true;
                              }}});
  } catch (const experiments::CertifyInterrupted&) {
    if (interrupted_by_signal) throw py::error_already_set();  // KeyboardInterrupt
    throw;
  }
  const experiments::CertificationDomain& domain = *c.domain;
  const experiments::CellVerdicts& v = c.verdicts;
  const std::size_t n = domain.plane_cells();
  const std::vector<std::string> axes = domain.axis_names();
  py::array_t<double> lo({py::ssize_t(n), py::ssize_t(axes.size())}), hi({py::ssize_t(n), py::ssize_t(axes.size())});
  auto l = lo.mutable_unchecked<2>();
  auto h = hi.mutable_unchecked<2>();
  std::vector<double> cell_lo, cell_hi;
  for (std::size_t cell = 0; cell < n; ++cell) {
    domain.cell_box(cell, cell_lo, cell_hi);
    for (std::size_t a = 0; a < axes.size(); ++a) l(py::ssize_t(cell), py::ssize_t(a)) = cell_lo[a], h(py::ssize_t(cell), py::ssize_t(a)) = cell_hi[a];
  }
  const experiments::CertificationSummary s = experiments::summarize(domain, v);
  py::dict d;
  d["run"] = run_dir;
  d["task"] = c.task.spec;
  d["axes"] = axes;
  d["lo"] = lo;
  d["hi"] = hi;
  d["learnt"] = copy_of<std::uint8_t, bool>(v.learnt);
  d["certified"] = copy_of<std::uint8_t, bool>(v.certified);
  d["exact"] = copy_of<std::uint8_t, bool>(v.exact);
  d["doomed"] = copy_of<std::uint8_t, bool>(v.doomed);
  d["claimed"] = copy_of<std::uint8_t, bool>(v.claimed);
  d["certified_share"] = copy_of<double, double>(v.certified_share);
  d["learnt_area"] = s.learnt_area;
  d["certified_area"] = s.certified_area;
  d["exact_area"] = s.exact_area;
  d["certified_of_learnt"] = s.certified_of_learnt;
  d["certified_of_exact"] = s.certified_of_exact;
  d["certified_outside_exact"] = v.certified_outside_exact;
  d["phase_bins"] = domain.phase_bins();
  d["boxes"] = v.boxes;
  d["seconds"] = v.seconds;
  return d;
}

}  // namespace

void bind_certify(py::module_& m) {
  m.def("certify", &certify, py::arg("run"), py::kw_only(), py::arg("task") = "", py::arg("cells") = std::pair<unsigned, unsigned>{81, 81},
        py::arg("phase") = "tracked", py::arg("arcs") = 0, py::arg("split") = 1, py::arg("refine") = 0, py::arg("horizon") = 1,
        py::arg("subdivide") = 0, py::arg("branches") = 16, py::arg("bounds") = "linear", py::arg("tie_margin") = 0.0, py::arg("threads") = 0,
        py::arg("progress") = true,
        "gdcbf certify on a run (a Run or its directory): where its safety policy provably keeps the task safe for ever. "
        "A dict: per cell of the plane (rows of 'lo' and 'hi', one column per axis in 'axes') the flags 'learnt', 'certified', "
        "'exact', 'doomed', 'claimed', 'certified_share' (the share of each cell's area certified: 0 or 1 without "
        "subdivide), and the areas and shares gdcbf certify prints.");
}

}  // namespace gdcbf::python
