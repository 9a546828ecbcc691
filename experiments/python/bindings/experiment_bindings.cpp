// Experiments for Python: run a config (file, YAML text) into a Result held in memory, whose
// datasets are numpy arrays and which writes the same HDF5 file as `passivearm run`; fit logs as
// `passivearm fit` does. The GIL is released while C++ works. Errors: a bad config raises
// ConfigError (a ValueError with key, file and line), other bad input ValueError, I/O OSError.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <regex>
#include <sstream>

#include "bindings.hpp"
#include "passivearm/experiments/fit_command.hpp"
#include "passivearm/experiments/io/config_yaml.hpp"
#include "passivearm/experiments/io/io_error.hpp"
#include "passivearm/experiments/io/result_file.hpp"
#include "passivearm/experiments/runner.hpp"
#include "passivearm/experiments/sweep.hpp"
#include "passivearm/experiments/table.hpp"
#include "passivearm/sim/plant.hpp"

namespace py = pybind11;

namespace passivearm::python {

namespace {

using experiments::SimulatedRun;

// The datasets of a run by their path in the result file (docs/results.md), copied to numpy.
py::dict Datasets(const Recording& r) {
  py::dict d;
  const int N = r.size;
  auto rows = [N](const auto& m) { return m.topRows(N); };
  d["/time"] = Eigen::VectorXd(r.time.head(N));
  d["/measured/q"] = RowMatrix(rows(r.measured_q));
  d["/measured/qd"] = RowMatrix(rows(r.measured_qd));
  d["/measured/p"] = RowMatrix(rows(r.measured_p));
  d["/state/q"] = RowMatrix(rows(r.state_q));
  d["/state/qd"] = RowMatrix(rows(r.state_qd));
  d["/control/tau"] = RowMatrix(rows(r.tau));
  d["/control/tau_applied"] = RowMatrix(rows(r.tau_applied));
  d["/control/brake"] = RowMatrixU8(rows(r.brake));
  d["/operational/p"] = RowMatrix(rows(r.p));
  d["/reference/p"] = RowMatrix(rows(r.ref_p));
  d["/reference/pd"] = RowMatrix(rows(r.ref_pd));
  d["/reference/pdd"] = RowMatrix(rows(r.ref_pdd));
  d["/reference/coordinate"] = RowMatrixI(rows(r.ref_coordinate));
  d["/diagnostics/singularity"] = Eigen::VectorXd(r.singularity.head(N));
  d["/diagnostics/det_m2h1"] = Eigen::VectorXd(r.det_m2h1.head(N));
  d["/diagnostics/det_j"] = Eigen::VectorXd(r.det_j.head(N));
  d["/diagnostics/control_status"] = Eigen::VectorXi(r.control_status.head(N));
  d["/diagnostics/kinetic_energy"] = Eigen::VectorXd(r.kinetic_energy.head(N));
  d["/diagnostics/work_in"] = Eigen::VectorXd(r.work_in.head(N));
  d["/diagnostics/work_loss"] = Eigen::VectorXd(r.work_loss.head(N));
  d["/diagnostics/lock_loss"] = Eigen::VectorXd(r.lock_loss.head(N));
  for (const RecordedSeries& s : r.series) {
    if (s.columns.empty()) {
      d[py::str(s.path)] = Eigen::VectorXd(s.values.col(0).head(N));
    } else {
      d[py::str(s.path)] = RowMatrix(s.values.topRows(N));
    }
  }
  return d;
}

py::dict MetricsDict(const experiments::Metrics& m) {
  py::dict d;
  d["controlled"] = m.controlled;
  d["compensating"] = m.compensating;
  d["steady_state_error_measured"] = m.steady_state_error_measured;
  d["steady_state_error_true"] = m.steady_state_error_true;
  d["rms_tracking_error"] = m.rms_tracking_error;
  d["settling_time"] = m.settling_time;
  d["overshoot"] = m.overshoot;
  d["max_abs_torque"] = m.max_abs_torque;
  d["max_abs_torque_applied"] = m.max_abs_torque_applied;
  d["drift_velocity"] = m.drift_velocity;
  d["adaptation_time_to_5_percent"] = m.adaptation_time_to_5_percent;
  d["adaptation_final_error"] = m.adaptation_final_error;
  return d;
}

// A config built for a loop closed in Python: its plant and its control side (the brake schedule
// and the laws, as `passivearm run` steps them).
struct PyExperiment {
  experiments::LoadedConfig loaded;
  std::unique_ptr<experiments::Experiment> experiment;
};

struct PyController {
  std::shared_ptr<PyExperiment> owner;
  std::unique_ptr<Supervisor> supervisor;
  int n = 0;
  Vector q, qd;  // the last step's measurement, in the law's bounded vectors
};

SimulatedRun Simulate(const experiments::LoadedConfig& lc, bool allow_large) {
  py::gil_scoped_release unlocked;
  return experiments::SimulateExperiment(lc.config, lc.source, allow_large);
}

}  // namespace

void BindExperiments(py::module_& m) {
  // ConfigError(message) with .key, .file, .line; ValueError for other bad input, so that
  // `except ValueError` catches both.
  static py::exception<experiments::ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const experiments::ConfigError& e) {
      const py::object type = config_error;  // the class, called to make an instance
      py::object instance = type(py::str(e.message()));
      instance.attr("key") = e.field();
      std::smatch where;
      const std::string& text = e.message();
      if (std::regex_search(text, where, std::regex("^(.*?):([0-9]+): "))) {
        instance.attr("file") = where[1].str();
        instance.attr("line") = std::stoi(where[2].str());
      } else {
        instance.attr("file") = py::none();
        instance.attr("line") = py::none();
      }
      PyErr_SetObject(config_error.ptr(), instance.ptr());
    } catch (const InvalidInput& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const experiments::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  py::class_<SimulatedRun>(m, "Result", R"doc(
A simulated run held in memory. datasets: {path: numpy array} as in the result file
(docs/results.md), metrics: the summary metrics, status and message as in the file's root
attributes; write(path) writes the same file as `passivearm run`.
)doc")
      .def_property_readonly("status", [](const SimulatedRun& r) { return r.attributes.status; })
      .def_property_readonly("message", [](const SimulatedRun& r) { return r.attributes.message; })
      .def_property_readonly("config", [](const SimulatedRun& r) { return r.attributes.config; })
      .def_property_readonly("warnings", [](const SimulatedRun& r) { return r.warnings; })
      .def_property_readonly("samples", [](const SimulatedRun& r) { return r.result.samples; })
      .def_property_readonly("wall_seconds", [](const SimulatedRun& r) { return r.wall_seconds; })
      .def_property_readonly("coordinates",
                             [](const SimulatedRun& r) { return r.recording.coordinate_names; })
      .def_property_readonly("datasets",
                             [](const SimulatedRun& r) { return Datasets(r.recording); })
      .def_property_readonly("metrics",
                             [](const SimulatedRun& r) { return MetricsDict(r.metrics); })
      .def(
          "write",
          [](const SimulatedRun& r, const std::string& path, bool overwrite) {
            py::gil_scoped_release unlocked;
            experiments::WriteResult(path, r.recording, r.metrics, r.attributes, overwrite);
          },
          py::arg("path"), py::arg("overwrite") = false,
          "Writes the result file (refuses an existing one without overwrite).");

  py::class_<PyController>(m, "Controller", R"doc(
The control side of a config (brake schedule, released and braked laws, singularity policy,
adaptation) as `passivearm run` steps it, for a loop closed elsewhere. Each sample: engage
brakes_at(t), then step(t, q, qd, engaged) with the measured state; send step's tau.
)doc")
      .def(
          "brakes_at",
          [](const PyController& c, double t) { return JointsOf(c.supervisor->BrakesAt(t), c.n); },
          py::arg("t"), "Joints whose brakes the schedule engages at t.")
      .def(
          "step",
          // q and qd by reference (no copy of a float64 numpy array); the step is returned by
          // reference too: it is the law's own output, valid until the next step.
          [](PyController& c, double t, const Eigen::Ref<const Eigen::VectorXd>& q,
             const Eigen::Ref<const Eigen::VectorXd>& qd,
             const std::vector<int>& engaged) -> const ControlOutput& {
            Require(q.size() == c.n, "q", std::to_string(c.n) + " values (one per joint)",
                    std::to_string(q.size()));
            Require(qd.size() == c.n, "qd", std::to_string(c.n) + " values (one per joint)",
                    std::to_string(qd.size()));
            c.q = q;
            c.qd = qd;
            return c.supervisor->Step(t, c.q, c.qd, MaskOf(engaged, c.n, "engaged"));
          },
          py::arg("t"), py::arg("q"), py::arg("qd"), py::arg("engaged"),
          py::return_value_policy::reference_internal,
          "One sample: the torque for the measured q, qd. The ControlStep is the law's own, "
          "overwritten by the next step (copy its tau to keep it).")
      .def_property_readonly(
          "brakes", [](const PyController& c) { return JointsOf(c.supervisor->brakes(), c.n); },
          "The brakes to command after the last step (a law may ask for all).")
      .def("reset", [](PyController& c) { c.supervisor->Reset(); });

  py::class_<Plant>(m, "Plant", R"doc(
The simulated arm of a config (its integrator, friction, brakes): set_torque, set_brakes, then
advance(t_next) holds the torque over the interval; False (and .error) if integration failed.
)doc")
      .def_property_readonly("time", &Plant::time)
      .def_property_readonly("q", [](const Plant& p) { return Eigen::VectorXd(p.q()); })
      .def_property_readonly("qd", [](const Plant& p) { return Eigen::VectorXd(p.qd()); })
      .def_property_readonly("engaged",
                             [](const Plant& p) { return JointsOf(p.engaged(), p.model().dof()); })
      .def_property_readonly("error", &Plant::error)
      .def(
          "set_torque",
          [](Plant& p, const Eigen::VectorXd& tau) {
            p.SetTorque(JointVector(tau, p.model().dof(), "tau"));
          },
          py::arg("tau"))
      .def(
          "set_brakes",
          [](Plant& p, const std::vector<int>& engaged) {
            p.SetBrakes(MaskOf(engaged, p.model().dof(), "engaged"));
          },
          py::arg("engaged"))
      .def(
          "advance",
          [](Plant& p, double t_next) {
            Require(t_next >= p.time(), "t_next", "a time not before the plant's", t_next);
            return p.Advance(t_next);
          },
          py::arg("t_next"));

  py::class_<PyExperiment, std::shared_ptr<PyExperiment>>(m, "Experiment", R"doc(
A config built as `passivearm run` builds it, for a loop closed in Python: plant() and
controller() share the experiment (use them, or Result-producing run(), not both at once).
)doc")
      .def_property_readonly("name", [](const PyExperiment& e) { return e.loaded.config.name; })
      .def_property_readonly("sample_time",
                             [](const PyExperiment& e) { return e.loaded.config.sample_time; })
      .def_property_readonly("duration",
                             [](const PyExperiment& e) { return e.loaded.config.duration; })
      .def_property_readonly("plant_model",
                             [](const PyExperiment& e) { return e.experiment->plant_model(); })
      .def_property_readonly("controller_model",
                             [](const PyExperiment& e) { return e.experiment->controller_model(); })
      .def_property_readonly(
          "coordinates", [](const PyExperiment& e) { return e.experiment->coordinates().Names(); })
      .def(
          "plant", [](PyExperiment& e) -> Plant& { return e.experiment->plant(); },
          py::return_value_policy::reference_internal)
      .def("controller", [](const std::shared_ptr<PyExperiment>& e) {
        PyController c;
        c.owner = e;
        c.supervisor = e->experiment->MakeSupervisor();
        c.n = e->experiment->plant_model().dof();
        return c;
      });
  auto build = [](experiments::LoadedConfig lc) {
    auto e = std::make_shared<PyExperiment>();
    e->loaded = std::move(lc);
    e->experiment = std::make_unique<experiments::Experiment>(e->loaded.config, e->loaded.source);
    return e;
  };
  m.def(
      "_experiment_file",
      [build](const std::string& path) { return build(experiments::LoadExperimentFile(path)); },
      py::arg("path"));
  m.def(
      "_experiment_text",
      [build](const std::string& text, const std::string& name, const std::string& base_dir) {
        return build(experiments::LoadExperimentText(text, name, base_dir));
      },
      py::arg("text"), py::arg("name"), py::arg("base_dir"));

  m.def(
      "_run_file",
      [](const std::string& path, bool allow_large) {
        return Simulate(experiments::LoadExperimentFile(path), allow_large);
      },
      py::arg("path"), py::arg("allow_large") = false);
  m.def(
      "_run_text",
      [](const std::string& text, const std::string& name, const std::string& base_dir,
         bool allow_large) {
        return Simulate(experiments::LoadExperimentText(text, name, base_dir), allow_large);
      },
      py::arg("text"), py::arg("name"), py::arg("base_dir"), py::arg("allow_large") = false);

  m.def(
      "_sweep",
      [](const std::string& file, const std::string& output, int jobs, bool allow_large) {
        experiments::SweepCommand cmd;
        cmd.file = file;
        cmd.output = output;
        cmd.jobs = jobs;
        cmd.allow_large = allow_large;
        std::ostringstream report;
        int status = 0;
        {
          py::gil_scoped_release unlocked;
          status = experiments::RunSweepCommand(cmd, report);
        }
        return py::make_tuple(status, report.str());
      },
      py::arg("file"), py::arg("output"), py::arg("jobs"), py::arg("allow_large"));
  m.def(
      "table",
      [](const std::vector<std::string>& inputs, const std::vector<std::string>& by,
         const std::vector<std::string>& metrics, const std::string& format,
         const std::string& units) {
        std::vector<experiments::SummaryCsv> summaries;
        for (const auto& in : inputs) summaries.push_back(experiments::ReadSummaryCsv(in));
        experiments::TableOptions o;
        o.by = by;
        o.metrics = metrics;
        o.format = format;
        o.units = units;
        return experiments::RobustnessTable(summaries, o);
      },
      py::arg("inputs"), py::arg("by") = std::vector<std::string>{},
      py::arg("metrics") = std::vector<std::string>{}, py::arg("format") = "md",
      py::arg("units") = "si",
      "The robustness table of sweep summaries (folders or summary.csv), as `passivearm table` "
      "prints it (docs/sweeps.md).");

  m.def(
      "_fit",
      [](const std::vector<std::string>& logs, const std::string& model, const std::string& params,
         const std::string& output, const std::string& method, double holdout,
         const std::vector<std::string>& validate, const std::vector<std::string>& fix,
         const std::string& torque, bool overwrite) {
        experiments::FitCommand cmd;
        cmd.logs = logs;
        cmd.model = model;
        cmd.params = params;
        cmd.output = output;
        cmd.method = method;
        cmd.holdout = holdout;
        cmd.validate = validate;
        cmd.fix = fix;
        cmd.torque = torque;
        cmd.overwrite = overwrite;
        std::ostringstream report, problems;
        int status = 0;
        {
          py::gil_scoped_release unlocked;
          status = experiments::RunFitCommand(cmd, report, problems);
        }
        return py::make_tuple(status, report.str(), problems.str());
      },
      py::arg("logs"), py::arg("model"), py::arg("params"), py::arg("output"), py::arg("method"),
      py::arg("holdout"), py::arg("validate"), py::arg("fix"), py::arg("torque"),
      py::arg("overwrite"));
}

}  // namespace passivearm::python
