#!/usr/bin/python3
"""Every shipped config's result file, dataset by dataset, against stored digests.

Usage: result_digests.py PASSIVEARM_CLI CONFIG_DIR WORK_DIR DIGESTS.json [--write]

Runs each config in CONFIG_DIR with the CLI and hashes every dataset (dtype, shape and raw
bytes) and the root `status` and `message`. With --write the digests replace DIGESTS.json
(do that only with the code whose behaviour is the reference); without it, any difference
fails and names the config and the dataset. Attributes that describe the run rather than
its numbers (`config` text, `version`) are not compared: a refactoring may reorder the
emitted YAML without changing a single number.
"""
import glob
import hashlib
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np


def digest(path):
    out = {}
    with h5py.File(path, "r") as f:
        for key in ("status", "message"):
            value = f.attrs.get(key, "")
            if isinstance(value, bytes):
                value = value.decode()
            out["@" + key] = str(value)

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                data = np.ascontiguousarray(obj[()])
                h = hashlib.sha256()
                h.update(f"{data.dtype.str}{data.shape}".encode())
                if data.dtype == object:  # variable-length strings: their text, not pointers
                    h.update("\0".join(v.decode() if isinstance(v, bytes) else str(v)
                                        for v in data.ravel()).encode())
                else:
                    h.update(data.tobytes())
                out["/" + name] = h.hexdigest()

        f.visititems(visit)
    return out


def main():
    cli, config_dir, work, digests_path = sys.argv[1:5]
    write = "--write" in sys.argv[5:]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    result = {}
    for config in sorted(glob.glob(os.path.join(config_dir, "*.yaml"))):
        name = os.path.splitext(os.path.basename(config))[0]
        run = subprocess.run([cli, "run", config, "-o", work],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if run.returncode not in (0, 1):  # 1: the run stopped with a status, still a result
            sys.exit(f"{name}: exit {run.returncode}: {run.stderr}")
        result[name] = digest(os.path.join(work, name + ".h5"))
    if write:
        with open(digests_path, "w") as f:
            json.dump(result, f, indent=1, sort_keys=True)
            f.write("\n")
        print(f"wrote {len(result)} configs to {digests_path}")
        return
    with open(digests_path) as f:
        expected = json.load(f)
    problems = []
    for name in sorted(set(expected) | set(result)):
        if name not in result:
            problems.append(f"{name}: config gone")
            continue
        if name not in expected:
            problems.append(f"{name}: new config without a stored digest")
            continue
        for key in sorted(set(expected[name]) | set(result[name])):
            a, b = expected[name].get(key), result[name].get(key)
            if a != b:
                problems.append(f"{name} {key}: expected {a}, got {b}")
    if problems:
        sys.exit("result files differ from the stored digests:\n  " + "\n  ".join(problems))
    print(f"{len(result)} configs, every dataset identical")


main()
