// The Python module h2vtol (README "Python"): the engine behind `h2vtol size --json`,
// `h2vtol analyze --json`, `h2vtol eval --fields` and `h2vtol eval` for Python callers (numpy,
// OpenTURNS, SALib). Each function takes the study as a path (or TOML text) and optional --set
// overrides, parsed by the CLI's own parser; an InputError becomes h2vtol.InputError, a subclass
// of ValueError, with the CLI's message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/engine/exec/eval_points.hpp"
#include "h2vtol/engine/report/analysis_report.hpp"
#include "h2vtol/engine/report/sizing_report.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/error.hpp"

namespace py = pybind11;

namespace {

using h2vtol::InputError;

std::vector<h2vtol::Override> overrides_of(const py::object& set) {
  std::vector<h2vtol::Override> out;
  if (set.is_none()) return out;
  if (py::isinstance<py::str>(set)) {  // one override given alone
    out.push_back(h2vtol::parse_override(set.cast<std::string>()));
    return out;
  }
  for (const py::handle item : set) {
    if (!py::isinstance<py::str>(item)) {
      throw InputError("set: each override is a string \"field=value\" (as --set), not " +
                       std::string(py::str(py::type::of(item).attr("__name__"))));
    }
    out.push_back(h2vtol::parse_override(item.cast<std::string>()));
  }
  return out;
}

// A path (str or os.PathLike) of a study file, or the TOML text of one (text with a newline or an
// '=' that names no file).
h2vtol::Study load(const py::object& study, const py::object& set) {
  const std::vector<h2vtol::Override> overrides = overrides_of(set);
  const std::string s = py::str(py::module_::import("os").attr("fspath")(study));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(s, ec) && s.find_first_of("\n=") != std::string::npos) {
    return h2vtol::parse_study(s, "<study text>", overrides);
  }
  return h2vtol::load_study(s, overrides);
}

py::object json_to_dict(const std::string& json) {
  return py::module_::import("json").attr("loads")(json);
}

py::object size(const py::object& study, const py::object& set) {
  const h2vtol::Study st = load(study, set);
  std::string json;
  {
    py::gil_scoped_release release;
    json = h2vtol::sizing_report_json(h2vtol::size_study(st));
  }
  return json_to_dict(json);
}

py::object analyze(const py::object& study, const py::object& set) {
  const h2vtol::Study st = load(study, set);
  std::string json;
  {
    py::gil_scoped_release release;
    json = h2vtol::analysis_report_json(h2vtol::analyze_as_built(st));
  }
  return json_to_dict(json);
}

std::string joined(const std::vector<std::string>& fields) {
  std::string out;
  for (const std::string& f : fields) out += (out.empty() ? "" : ", ") + f;
  return out;
}

// `inputs` as the kernel's columns: a 2-D array (n x d, columns in `fields` order) or a dict
// {field: 1-D array}. Any real dtype is read as float64.
h2vtol::PointColumns columns_of(const py::object& inputs, const std::vector<std::string>& fields) {
  const py::module_ np = py::module_::import("numpy");
  const std::string expected = " (the study's " + std::to_string(fields.size()) +
                               " columns, in this order: " + joined(fields) + ")";
  const auto as_real = [&](const py::handle value, const std::string& what) {
    const py::array a = np.attr("asarray")(value);
    const char kind = a.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u') {
      throw InputError(what + ": dtype " + std::string(py::str(a.dtype())) +
                       ", expected float64 numbers" + expected);
    }
    return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  };
  h2vtol::PointColumns p;
  p.fields = fields;
  if (py::isinstance<py::dict>(inputs)) {
    const py::dict d = inputs.cast<py::dict>();
    for (const auto& [key, value] : d) {
      const std::string name = py::str(key);
      bool known = false;
      for (const std::string& f : fields) known = known || f == name;
      if (!known) throw InputError("inputs[\"" + name + "\"]: not a sampled field of the study" + expected);
    }
    bool first = true;
    for (const std::string& f : fields) {
      if (!d.contains(f)) throw InputError("inputs: no column \"" + f + "\"" + expected);
      const auto a = as_real(d[py::str(f)], "inputs[\"" + f + "\"]");
      if (a.ndim() != 1) {
        throw InputError("inputs[\"" + f + "\"]: a " + std::to_string(a.ndim()) +
                         "-D array, expected a 1-D array" + expected);
      }
      const uint64_t n = static_cast<uint64_t>(a.shape(0));
      if (first) {
        p.points = n;
        p.values.reserve(fields.size() * n);
        first = false;
      } else if (n != p.points) {
        throw InputError("inputs[\"" + f + "\"]: " + std::to_string(n) + " values, the first column has " +
                         std::to_string(p.points) + expected);
      }
      p.values.insert(p.values.end(), a.data(), a.data() + n);
    }
    return p;
  }
  const auto a = as_real(inputs, "inputs");
  if (a.ndim() != 2 || static_cast<size_t>(a.shape(1)) != fields.size()) {
    std::string shape;
    for (py::ssize_t k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
    throw InputError("inputs: an array of shape (" + shape + "), expected (points, " +
                     std::to_string(fields.size()) + ")" + expected);
  }
  p.points = static_cast<uint64_t>(a.shape(0));
  const size_t d = fields.size();
  p.values.resize(d * p.points);
  const double* v = a.data();
  for (uint64_t j = 0; j < p.points; ++j) {
    for (size_t k = 0; k < d; ++k) p.values[k * p.points + j] = v[j * d + k];
  }
  return p;
}

// Column `offset / n` of v as a 1-D array without a copy: the arrays are views of v, moved to the
// heap and freed with the last of them (a copy of the columns and its page faults took as long as
// the evaluation itself for 200 000 points).
template <typename T>
struct Columns {
  std::shared_ptr<std::vector<T>> values;
  py::capsule owner;
  explicit Columns(std::vector<T>&& v)
      : values(std::make_shared<std::vector<T>>(std::move(v))),
        owner(new std::shared_ptr<std::vector<T>>(values),
              [](void* p) { delete static_cast<std::shared_ptr<std::vector<T>>*>(p); }) {}
  py::array_t<T> column(size_t offset, size_t n) const {
    return py::array_t<T>({static_cast<py::ssize_t>(n)}, {static_cast<py::ssize_t>(sizeof(T))},
                          values->data() + offset, owner);
  }
};

// The study (at a fixed address: a kernel may refer to it), its kernel and their input columns.
struct Kernel {
  std::unique_ptr<const h2vtol::Study> study;
  std::unique_ptr<h2vtol::SampleKernel> kernel;
  std::vector<std::string> fields;
};

Kernel kernel_of(const py::object& study, const py::object& set) {
  Kernel k;
  k.study = std::make_unique<const h2vtol::Study>(load(study, set));
  {
    py::gil_scoped_release release;  // the nominal design is sized here
    k.kernel = h2vtol::eval_kernel(*k.study);
  }
  k.fields = h2vtol::point_fields(*k.study, *k.kernel);
  return k;
}

py::list list_of(const std::vector<std::string>& v) {
  py::list out;
  for (const std::string& s : v) out.append(s);
  return out;
}

py::dict evaluate_with(const Kernel& k, const py::object& inputs, int64_t first_index, int threads) {
  if (first_index < 0) throw InputError("first_index = " + std::to_string(first_index) + ": at least 0");
  if (threads < 0) throw InputError("threads = " + std::to_string(threads) + ": 0 (all cores) or more");
  const h2vtol::PointColumns points = columns_of(inputs, k.fields);
  h2vtol::EvalResult r;
  {
    py::gil_scoped_release release;
    r = h2vtol::evaluate_points(*k.kernel, *k.study, points, static_cast<uint64_t>(first_index), threads);
  }
  py::dict out;
  const size_t n = static_cast<size_t>(r.points);
  const Columns<double> outputs(std::move(r.outputs_values));
  for (size_t o = 0; o < r.outputs.size(); ++o) out[py::str(r.outputs[o].name)] = outputs.column(o * n, n);
  out["status"] = Columns<uint8_t>(std::move(r.status)).column(0, n);
  out["failure_modes"] = Columns<uint32_t>(std::move(r.failures)).column(0, n);
  return out;
}

py::dict evaluate(const py::object& study, const py::object& inputs, int64_t first_index, int threads,
                  const py::object& set) {
  return evaluate_with(kernel_of(study, set), inputs, first_index, threads);
}

}  // namespace

PYBIND11_MODULE(h2vtol, m) {
  m.doc() = R"doc(h2vtol: the hydrogen fuel-cell VTOL engine from Python (README "Python").

Every function takes `study`, the path of a study file (str or os.PathLike) or the TOML text
of one, and `set`, a list of "field=value" overrides as `--set` takes them (None: none).
Bad input raises h2vtol.InputError (a ValueError) with the message the h2vtol tool prints:
the file, the field and its allowed range.

  size(study, set=None) -> dict       the sized nominal design (`h2vtol size STUDY --json`)
  analyze(study, set=None) -> dict    the aircraft as built flies its mission (`analyze --json`)
  fields(study, set=None) -> list     the input columns of evaluate (`h2vtol eval STUDY --fields`)
  evaluate(study, inputs, first_index=0, threads=0, set=None) -> dict of numpy arrays
                                      the study's model at given points (`h2vtol eval`)
  Model(study, set=None)              loaded and sized once: .fields, .evaluate(inputs, ...)

Status codes (the "status" array) and failure bits ("failure_modes") are those of a results
file's /status and /failure_modes (results/README.md); status_names and failure_mode_names list
them by code and bit.)doc";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  m.attr("__version__") = H2VTOL_VERSION;
  py::list status_names;
  for (int s = 0; s < h2vtol::kStatusCount; ++s) status_names.append(std::string(h2vtol::status_name(s)));
  m.attr("status_names") = status_names;
  py::list bit_names;
  for (int b = 0; b < h2vtol::kFailureBitCount; ++b) bit_names.append(std::string(h2vtol::failure_bit_name(b)));
  m.attr("failure_mode_names") = bit_names;

  m.def("fields", [](const py::object& study, const py::object& set) { return list_of(kernel_of(study, set).fields); },
        py::arg("study"), py::arg("set") = py::none(),
        R"doc(The sampled fields each point of evaluate() gives, in column order (the header
`h2vtol eval STUDY --fields` prints; a choice field takes its index).)doc");
  m.def("size", &size, py::arg("study"), py::arg("set") = py::none(),
        R"doc(The study's nominal design, sized: the object `h2vtol size STUDY --json` prints (its
"status" says whether the mass closure converged, its checks whether the design passes).)doc");
  m.def("analyze", &analyze, py::arg("study"), py::arg("set") = py::none(),
        R"doc(The aircraft as built ([as_built]) flies the study's mission: the object
`h2vtol analyze STUDY --json` prints.)doc");
  m.def("evaluate", &evaluate, py::arg("study"), py::arg("inputs"), py::arg("first_index") = 0,
        py::arg("threads") = 0, py::arg("set") = py::none(),
        R"doc(The study's model at the given points, as `h2vtol eval` (reliability, design_space,
transition and nested studies).

inputs: a 2-D array, one row per point, its columns in fields(study) order (float64; other
        real dtypes are converted), or a dict {field: 1-D array} with every field.
first_index: point j is sample first_index + j: its per-sample random streams (a transition's
        turbulence) are that sample's, so the /inputs of a results file given with
        first_index=0 reproduce its /outputs, /status and /failure_modes bit for bit.
threads: TBB threads (0: all cores); the result does not depend on it. The GIL is released
        while the points are evaluated.

Returns a dict of 1-D numpy arrays, one entry per point: every output of the study's kind
(float64, the limit state and the margins among them, as a results file's /outputs), "status"
(uint8) and "failure_modes" (uint32). A point outside a field's allowed range (NaN included)
is not an error: its status is input_out_of_range.)doc");

  py::class_<Kernel>(m, "Model", R"doc(Model(study, set=None): the study loaded and its nominal design sized
once, for many evaluate() calls (an optimiser or FORM calling one point at a time).)doc")
      .def(py::init(&kernel_of), py::arg("study"), py::arg("set") = py::none())
      .def_property_readonly("fields", [](const Kernel& k) { return list_of(k.fields); },
                             "the input columns, as h2vtol.fields(study)")
      .def("evaluate", &evaluate_with, py::arg("inputs"), py::arg("first_index") = 0,
           py::arg("threads") = 0, "as h2vtol.evaluate(study, inputs, ...) with this model's study");
}
