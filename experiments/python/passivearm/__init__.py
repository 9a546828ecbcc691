"""passivearm: manipulators with passive joints (Arai & Tachi 1991 and beyond), from Python.

    import passivearm as pa
    arm = pa.Model.paper_arm()
    M = arm.mass_matrix([0.1, 0.2])
    result = pa.run("experiments/configs/fig5a_ideal.yaml")     # or YAML text, or a dict
    result.datasets["/operational/p"], result.metrics["steady_state_error_true"]
    result.write("out/fig5a_ideal.h5")                           # the file `passivearm run` writes
    fit = pa.fit(["out/excite_ideal.h5"], model="experiments/configs/excite_ideal.yaml",
                 params="m2,D1,JM")                               # estimates, std, status, ...

The compiled part is `_passivearm` (pybind11); docs/python.md describes every name.
"""
import os
import shutil
import tempfile

from ._passivearm import (  # noqa: F401
    AdaptiveController, BaseParameters, BrakeEngagedController, ChainDescription, ConfigError,
    Controller, ControlStep, Experiment, JointDescription, JointSpaceController, Law,
    LinkDescription, Model, OperationalController, OperationalCoordinates, Parametrization,
    PiecewiseLinearProfile, Plant, PointToPointController, PolynomialProfile, Profile, Reference,
    Result, SingularityGuard, SingularityReport, SinusoidProfile, StepProfile, StictionDescription,
    TrapezoidalProfile, base_parameters, paper_arm, table, uniform_chain, __version__)
from . import _passivearm

__all__ = [
    "AdaptiveController", "base_parameters", "BaseParameters", "BrakeEngagedController",
    "ChainDescription", "ConfigError", "Controller", "ControlStep", "Experiment", "experiment",
    "fit", "FitError", "FitResult", "JointDescription", "JointSpaceController", "Law",
    "LinkDescription", "Model", "OperationalController", "OperationalCoordinates", "paper_arm",
    "Parametrization", "PiecewiseLinearProfile", "Plant", "PointToPointController",
    "PolynomialProfile", "Profile", "Reference", "Result", "run", "SingularityGuard",
    "SingularityReport", "SinusoidProfile", "StepProfile", "StictionDescription", "sweep",
    "table", "TrapezoidalProfile", "uniform_chain",
]


def _yaml_of(config):
    """A dict as YAML text; numpy scalars and arrays are written as numbers and lists."""
    import numpy as np
    import yaml  # Debian's python3-yaml

    class Dumper(yaml.SafeDumper):
        pass

    Dumper.add_multi_representer(np.generic, lambda d, v: d.represent_data(v.item()))
    Dumper.add_multi_representer(np.ndarray, lambda d, v: d.represent_data(v.tolist()))
    return yaml.dump(config, Dumper=Dumper, sort_keys=False)


def _load(config, from_file, from_text, *extra):
    """A config given as a path, YAML text or a dict, to one of the module's loaders."""
    if isinstance(config, dict):
        return from_text(_yaml_of(config), "(dict)", os.getcwd(), *extra)
    if isinstance(config, os.PathLike) or (isinstance(config, str) and "\n" not in config):
        return from_file(os.fspath(config), *extra)
    if isinstance(config, str):
        return from_text(config, "(text)", os.getcwd(), *extra)
    raise TypeError(f"config: expected a path, YAML text or a dict, got {type(config).__name__}")


def run(config, *, allow_large=False):
    """Simulates an experiment config and returns its Result (nothing is written).

    config: a path to a YAML file (str or os.PathLike), YAML text (a str holding a newline), or a
    dict with the config's sections. Relative model_file paths resolve against the file's folder
    (the working folder for text and dicts). A bad config raises ConfigError with .key, .file
    and .line; the GIL is released while the run simulates.
    """
    return _load(config, _passivearm._run_file, _passivearm._run_text, allow_large)


def experiment(config):
    """Builds a config as `passivearm run` does, without running it: an Experiment whose plant()
    and controller() close the loop in Python (same config forms and errors as run)."""
    return _load(config, _passivearm._experiment_file, _passivearm._experiment_text)


class FitError(RuntimeError):
    """A fit that could not be made (not identifiable, solver failure); .report holds its text."""

    def __init__(self, message, report, status):
        super().__init__(message)
        self.report = report
        self.status = status


class FitResult:
    """What `passivearm fit` wrote, read back: names, value, std, start, covariance,
    correlation, status, message, report, and (with held-back data) validation with the fitted
    and the starting model's NRMS per joint; path names the OUTPUT.h5 file."""

    def __init__(self, path, report):
        import h5py
        import numpy as np

        def text(v):
            return v.decode() if isinstance(v, bytes) else str(v)

        self.path = path
        self.report = report
        with h5py.File(path, "r") as f:
            self.status = text(f.attrs["status"])
            self.message = text(f.attrs["message"])
            self.names = [text(n) for n in f.attrs["names"]]
            g = f["/estimates"]
            self.value = g["value"][()]
            self.std = g["std"][()]
            self.start = g["start"][()] if "start" in g else np.full(len(self.names), np.nan)
            self.covariance = g["covariance"][()]
            self.correlation = g["correlation"][()]
            self.combinations = [text(c) for c in f["/identifiability"].attrs["combinations"]]
            self.validation = None
            if "/validation" in f:
                v = f["/validation"]
                self.validation = {k: v[k][()] for k in ("nrms_fitted", "nrms_start",
                                                          "rms_fitted", "rms_start")}

    def __getitem__(self, name):
        return self.value[self.names.index(name)]

    def __repr__(self):
        entries = ", ".join(f"{n}={v:.6g}±{s:.2g}" for n, v, s in zip(self.names, self.value,
                                                                      self.std))
        return f"FitResult({self.status}: {entries})"


def fit(logs, *, model, params="base", method="equation", holdout=0.0, validate=(), fix=(),
        torque="auto", output=None, overwrite=False):
    """Fits dynamic parameters to logs exactly as `passivearm fit` does (docs/identification.md)
    and returns a FitResult. output: OUTPUT path without extension (OUTPUT.h5 and OUTPUT.yaml are
    written; default a fresh temporary folder). fix: "NAME=VALUE" strings."""
    if isinstance(logs, (str, os.PathLike)):
        logs = [logs]
    folder = None  # the temporary folder made here, removed again if the fit fails
    if output is None:
        folder = tempfile.mkdtemp(prefix="passivearm_fit_")
        output = os.path.join(folder, "fit")
    try:
        status, report, problems = _passivearm._fit(
            [os.fspath(l) for l in logs], os.fspath(model), params, os.fspath(output), method,
            float(holdout), [os.fspath(v) for v in validate], list(fix), torque, overwrite)
        if status != 0:
            raise FitError(problems.strip() or report.strip(), report, status)
    except BaseException:
        if folder is not None:
            shutil.rmtree(folder, ignore_errors=True)
        raise
    return FitResult(os.fspath(output) + ".h5", report)


def sweep(file, *, output=None, jobs=0, allow_large=False):
    """Runs a sweep file as `passivearm sweep` does (docs/sweeps.md; resumable, jobs = 0: every
    core) into `output` (default out/<sweep name>) and returns its summary rows, one dict per
    run with the summary.csv columns (numbers as floats where they are numbers)."""
    import csv
    status, report = _passivearm._sweep(os.fspath(file), os.fspath(output or ""), int(jobs),
                                        allow_large)
    folder = output or report.rsplit("-> ", 1)[-1].strip().rsplit("/summary.csv", 1)[0]
    with open(os.path.join(folder, "summary.csv"), newline="") as f:
        rows = list(csv.DictReader(f))

    def value(text):
        try:
            return float(text)
        except ValueError:
            return text
    return [{k: (value(v) if k not in ("name", "status", "message") and not
                 k.startswith(("axis:", "draw:")) else v) for k, v in r.items()} for r in rows]
