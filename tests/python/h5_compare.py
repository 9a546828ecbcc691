"""Two HDF5 files compared dataset by dataset (dtype, shape, bytes; strings by text)."""
import h5py
import numpy as np


def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                out["/" + name] = obj[()]
        f.visititems(visit)
    return out


def differences(a, b):
    da, db = datasets(a), datasets(b)
    problems = [f"{k}: only in one file" for k in sorted(set(da) ^ set(db))]
    for k in sorted(set(da) & set(db)):
        x, y = np.asarray(da[k]), np.asarray(db[k])
        if x.dtype == object:
            same = x.shape == y.shape and list(x.ravel()) == list(y.ravel())
        else:
            same = x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes()
        if not same:
            problems.append(f"{k}: differs")
    return problems
