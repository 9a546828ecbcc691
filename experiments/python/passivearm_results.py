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
REQUIRED = ("/time", "/measured/q", "/control/tau", "/control/brake")


class Result:
    def __init__(self, path):
        self.path = path
        self.data = {}
        self.units = {}
        self.attrs = {}
        self.metrics = {}
        self.coordinates = []
        with h5py.File(path, "r") as f:
            for k, v in f.attrs.items():
                self.attrs[k] = v.decode() if isinstance(v, bytes) else v
            if self.attrs.get("schema") != SCHEMA:
                raise ValueError(f"{path}: expected schema {SCHEMA}, got {self.attrs.get('schema')!r}")
            for name in REQUIRED:
                if name not in f:
                    raise ValueError(f"{path}: expected dataset {name}, got none")

            def visit(name, obj):
                if isinstance(obj, h5py.Dataset):
                    key = "/" + name
                    self.data[key] = obj[()]
                    u = obj.attrs.get("units")
                    self.units[key] = u.decode() if isinstance(u, bytes) else u

            f.visititems(visit)
            if "/operational/p" in f:
                self.coordinates = [c.decode() if isinstance(c, bytes) else c
                                    for c in f["/operational/p"].attrs["coordinates"]]
            if "metrics" in f:
                for k in f["metrics"]:
                    self.metrics[k] = f["metrics"][k][()]
        n = len(self.data["/time"])
        for name in REQUIRED:
            if self.data[name].shape[0] != n:
                raise ValueError(f"{path}: {name}: expected {n} samples, got {self.data[name].shape[0]}")

    def __getitem__(self, key):
        short = {"time": "/time", "q": "/measured/q", "tau": "/control/tau", "brake": "/control/brake"}
        return self.data[short.get(key, key)]

    def __contains__(self, key):
        return key in self.data


def read(path):
    return Result(path)
