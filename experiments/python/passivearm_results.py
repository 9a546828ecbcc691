"""Reader for passivearm result files (schema passivearm/1), with h5py.

    import passivearm_results as pr
    run = pr.read("out/fig5a_ideal.h5")
    run["time"], run["/operational/p"], run.attrs["status"], run.metrics["drift_velocity"]

Every dataset comes back as a numpy array under its HDF5 path (and under the short names
time, q, tau, brake for the four datasets every log has).
"""
import h5py
import numpy as np

SCHEMA = "passivearm/1"


class SchemaError(ValueError):
    """A file that is not a passivearm/1 log, or one missing what every log has."""
REQUIRED = ("/time", "/measured/q", "/control/tau", "/control/brake")


class Result:
    def __init__(self, path):
        self.path = path
        self.data = {}
        self.units = {}
        self.attrs = {}
        self.metrics = {}
        self.coordinates = []
        self.group_attrs = {}
        with h5py.File(path, "r") as f:
            for k, v in f.attrs.items():
                self.attrs[k] = v.decode() if isinstance(v, bytes) else v
            if self.attrs.get("schema") != SCHEMA:
                raise SchemaError(f"{path}: expected schema {SCHEMA}, got {self.attrs.get('schema')!r}")
            for name in REQUIRED:
                if name not in f:
                    raise SchemaError(f"{path}: expected dataset {name}, got none")

            def visit(name, obj):
                if isinstance(obj, h5py.Dataset):
                    key = "/" + name
                    self.data[key] = obj[()]
                    u = obj.attrs.get("units")
                    self.units[key] = u.decode() if isinstance(u, bytes) else u

            f.visititems(visit)
            for group in ("/adaptation", "/metrics", "/diagnostics"):
                if group in f:
                    self.group_attrs[group] = {
                        k: ([text(x) for x in v] if hasattr(v, "__len__") and not
                            isinstance(v, (str, bytes)) else text(v) if isinstance(v, bytes) else v)
                        for k, v in f[group].attrs.items()}
            if "/operational/p" in f:
                self.coordinates = [c.decode() if isinstance(c, bytes) else c
                                    for c in f["/operational/p"].attrs["coordinates"]]
            if "metrics" in f:
                for k in f["metrics"]:
                    self.metrics[k] = f["metrics"][k][()]
        n = len(self.data["/time"])
        for name in REQUIRED:
            if self.data[name].shape[0] != n:
                raise SchemaError(f"{path}: {name}: expected {n} samples, got {self.data[name].shape[0]}")

    def config(self):
        """The resolved config as a dict, or None (imported logs carry none)."""
        if not self.attrs.get("config"):
            return None
        import yaml  # Debian's python3-yaml (scripts/setup-debian.sh)
        return yaml.safe_load(self.attrs["config"])

    def attribute(self, group, name):
        return self.group_attrs.get(group, {}).get(name)

    def __getitem__(self, key):
        short = {"time": "/time", "q": "/measured/q", "tau": "/control/tau", "brake": "/control/brake"}
        return self.data[short.get(key, key)]

    def __contains__(self, key):
        return key in self.data


def text(value):
    return value.decode() if isinstance(value, bytes) else value


def read(path):
    return Result(path)


def lengths_of(config):
    return np.array([link["length"] for link in config["robot"]["links"]], dtype=float)


def active_of(config):
    return np.array([j["type"] == "active" for j in config["robot"]["joints"]])


def link_points(q, lengths):
    """Joint and tip positions of a planar chain (angles relative, as in the model): (..., n+1)
    arrays of x and y, the base first."""
    th = np.cumsum(q, axis=-1)
    zero = np.zeros(q.shape[:-1] + (1,))
    xs = np.concatenate([zero, np.cumsum(lengths * np.cos(th), axis=-1)], axis=-1)
    ys = np.concatenate([zero, np.cumsum(lengths * np.sin(th), axis=-1)], axis=-1)
    return xs, ys
