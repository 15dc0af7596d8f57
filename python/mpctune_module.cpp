// The Python module: import mpctune. The library layers (config, study, codegen) with the same
// JSON report as `mpctune --json`, as plain dicts, and the simulated traces as numpy arrays.
// Errors are mpctune.Error, with the same kind, field, value, expected, file, line and message
// as the program's.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "input.hpp"
#include "mpctune/codegen/header.hpp"
#include "mpctune/config/config.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/core/version.hpp"
#include "mpctune/study/study.hpp"
#include "report.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace mpctune::python {
namespace {

/// A config as loaded: its name in messages, its text, and overrides of `set`.
struct LoadedSource {
  std::string file;
  std::string text;
  std::vector<Override> overrides;
  LoadedConfig loaded;
};

py::object& error_type() {
  static auto* type = new py::object();  // set once at import; never destroyed after Python is
  return *type;
}

[[noreturn]] void raise(const Error& e) {
  py::object error = error_type()(e.what());
  error.attr("kind") = e.kind() == ErrorKind::kInfeasible ? "infeasible" : "invalid_input";
  error.attr("field") = e.field();
  error.attr("value") = e.value();
  error.attr("expected") = e.expected();
  error.attr("file") = e.file();
  error.attr("line") = e.line();
  PyErr_SetObject(error_type().ptr(), error.ptr());
  throw py::error_already_set();
}

template <typename F>
auto guarded(F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    raise(e);
  }
}

std::vector<Override> overrides_of(const py::dict& set) {
  std::vector<Override> out;
  py::module_ json = py::module_::import("json");
  for (const auto& [key, value] : set) {
    // A Python value becomes YAML through JSON (which YAML reads); a string goes as it is.
    const std::string text =
        py::isinstance<py::str>(value) ? value.cast<std::string>() : json.attr("dumps")(value).cast<std::string>();
    out.push_back({key.cast<std::string>(), text});
  }
  return out;
}

LoadedSource load(const py::object& source, const py::dict& set) {
  LoadedSource c;
  if (py::isinstance<py::dict>(source)) {
    c.file = "<dict>";
    c.text = py::module_::import("json").attr("dumps")(source).cast<std::string>();
  } else {
    c.file = py::str(py::module_::import("os").attr("fspath")(source)).cast<std::string>();
    c.text = guarded([&] { return cli::read_config_file(c.file); });
  }
  c.overrides = overrides_of(set);
  c.loaded = guarded([&] { return load_config(c.file, c.text, c.overrides); });
  return c;
}

py::array_t<double> array(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

/// The study as the program's JSON report, a dict; "traces" holds each scenario's samples.
py::dict run(const LoadedSource& c, StudyCommand command, bool header) {
  cli::Report report;
  report.command = to_string(command);
  report.config_file = c.file;
  guarded([&] {
    try {
      static_cast<Study&>(report) = run_study(command, c.loaded.config, header);
      report.exit_code = cli::exit_code(report.verdict);
      if (report.artifact) {
        // The header as NAME_gains.h, which a calibration source file includes by that name.
        std::vector<std::string> overrides;  // as --set KEY=VALUE would give them
        for (const Override& o : c.overrides) overrides.push_back(o.key + "=" + o.value);
        const HeaderSource source{std::filesystem::path(c.file).filename().string(), c.text,
                                  c.loaded.config.name + "_gains.h", overrides};
        report.header_text = render_header(*report.artifact, source);
        if (report.artifact->calibration) report.calibration_text = render_calibration_source(*report.artifact, source);
      }
    } catch (const Error& e) {
      throw locate(e, c.loaded.source);
    }
    return 0;
  });
  py::dict out = py::module_::import("json").attr("loads")(cli::to_json(report).dump());
  if (report.closed_loop) {
    py::dict traces;
    for (const ScenarioResult& s : report.closed_loop->scenarios) {
      py::dict t;
      t["t_s"] = array(s.trace.t_s);
      t["output"] = array(s.trace.output);
      t["target"] = array(s.trace.target);
      t["torque_Nm"] = array(s.trace.torque_Nm);
      t["disturbance_Nm"] = array(s.trace.disturbance_Nm);
      t["estimate_Nm"] = array(s.trace.estimate_Nm);
      traces[py::str(s.scenario.name)] = t;
    }
    out["traces"] = traces;
    out["traces_units"] = report.closed_loop->units;
  }
  if (header)
    out["header_text"] = report.header_text.empty() ? py::object(py::none()) : py::object(py::str(report.header_text));
  if (!report.calibration_text.empty()) out["calibration_text"] = report.calibration_text;
  return out;
}

LoadedSource as_config(const py::object& config) {
  return py::isinstance<LoadedSource>(config) ? config.cast<LoadedSource>() : load(config, py::dict());
}

}  // namespace
}  // namespace mpctune::python

PYBIND11_MODULE(mpctune, m) {
  using namespace mpctune::python;
  using mpctune::StudyCommand;
  m.doc() = "mpctune: from a gear-shift speed requirement to verified MPC gains";
  m.attr("__version__") = MPCTUNE_VERSION;
  py::object builtins = py::module_::import("builtins");
  error_type() = builtins.attr("type")(
      "Error", py::make_tuple(builtins.attr("Exception")),
      py::dict("__module__"_a = "mpctune", "__doc__"_a = "Invalid input or an infeasible request, with the field, "
                                                         "the value, what was expected and where"));
  m.attr("Error") = error_type();
  py::class_<LoadedSource>(m, "Config", "A config, read and checked (load_config)")
      .def_property_readonly("name", [](const LoadedSource& c) { return c.loaded.config.name; })
      .def_property_readonly("file", [](const LoadedSource& c) { return c.file; })
      .def("__repr__",
           [](const LoadedSource& c) { return "<mpctune.Config " + c.loaded.config.name + " from " + c.file + ">"; });
  m.def("load_config", &load, py::arg("source"), py::arg("set") = py::dict(),
        "Reads a config from a path or a dict (the YAML's structure), with `set` giving key paths "
        "values as `mpctune --set` does. Raises mpctune.Error for invalid input.");
  const char* returns =
      " Takes a Config or what load_config takes; returns the JSON report of the "
      "command as a dict, with the simulated traces as numpy arrays under 'traces'.";
  m.def(
      "design", [](const py::object& c) { return run(as_config(c), StudyCommand::kDesign, false); }, py::arg("config"),
      (std::string("Plant, discrete plant, poles and Ackermann gain (mpctune design).") + returns).c_str());
  m.def(
      "tune", [](const py::object& c, bool header) { return run(as_config(c), StudyCommand::kTune, header); },
      py::arg("config"), py::arg("header") = false,
      (std::string("Design, weights, closed loop and verdict (mpctune tune); with header=True the gain "
                   "header's text under 'header_text' when the verdict is pass.") +
       returns)
          .c_str());
  m.def(
      "verify", [](const py::object& c) { return run(as_config(c), StudyCommand::kVerify, false); }, py::arg("config"),
      (std::string("The config's weights checked (mpctune verify).") + returns).c_str());
  m.def(
      "simulate", [](const py::object& c) { return run(as_config(c), StudyCommand::kSim, false); }, py::arg("config"),
      (std::string("The closed-loop scenarios, no verdict (mpctune sim).") + returns).c_str());
}
