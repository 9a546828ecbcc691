#!/usr/bin/python3
"""The malformed-input corpus: every case must end with its exit code, its message fragment, no
crash or hang (10 s each) and, on exit 2, nothing written.

Usage: corpus.py PASSIVEARM_CLI CORPUS_DIR WORK_DIR [KIND...]

KIND is configs, logs, csvs or sweeps (default: all); CORPUS_DIR holds KIND.txt, one case a
line (the format is in each file's header). Cases are made in WORK_DIR from shipped files: the
configs of experiments/configs, the result of excite_ideal (logs), data/lab_arm's session and
map (csvs), tests/experiments/sweeps/mpi_small.yaml (sweeps).
"""
import concurrent.futures
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CONFIGS = os.path.join(ROOT, "experiments", "configs")


def cases(path):
    with open(path) as f:
        for number, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            base, rest = line.split(" | ", 1)
            edit, code, fragment = rest.rsplit(" | ", 2)
            yield number, base, edit, int(code), fragment


def parse_key(key):
    """'reference[0].final' -> ['reference', 0, 'final']"""
    parts = []
    for token in key.split("."):
        m = re.fullmatch(r"([^\[]+)((?:\[\d+\])*)", token)
        parts.append(m.group(1))
        parts += [int(i) for i in re.findall(r"\[(\d+)\]", m.group(2))]
    return parts


def apply_edit(doc, edit):
    if edit.endswith(" -"):
        *path, last = parse_key(edit[:-2])
        for p in path:
            doc = doc[p]
        del doc[last]
        return
    key, value = edit.split(" = ", 1)
    *path, last = parse_key(key)
    for p in path:
        if isinstance(p, str) and p not in doc:
            doc[p] = {}
        doc = doc[p]
    doc[last] = yaml.safe_load(value)


def edited_text(base, edit, folder):
    """The case's file text, or bytes for a whole-file case."""
    if edit.startswith("text: "):
        return edit[len("text: "):].encode("latin-1").decode("unicode_escape").encode("utf-8",
                                                                                      "surrogatepass")
    with open(os.path.join(CONFIGS, base + ".yaml")) as f:
        doc = yaml.safe_load(f)
    apply_edit(doc, edit)
    return yaml.safe_dump(doc, sort_keys=False, allow_unicode=True).encode()


def run(cli, args, out_dir, code, fragment, label):
    try:
        p = subprocess.run([cli] + args, capture_output=True, text=True, timeout=10,
                           errors="replace")
    except subprocess.TimeoutExpired:
        return f"{label}: hang (killed after 10 s)"
    problems = []
    if p.returncode != code:
        problems.append(f"exit {p.returncode}, expected {code}")
    if p.returncode < 0:
        problems.append(f"killed by signal {-p.returncode}")
    if fragment.lower() not in p.stderr.lower():
        problems.append(f"message without '{fragment}'")
    if code == 2 and os.path.exists(out_dir) and os.listdir(out_dir):
        problems.append(f"left {os.listdir(out_dir)}")
    if problems:
        return f"{label}: " + "; ".join(problems) + f"\n    stderr: {p.stderr.strip()[:300]}"
    return None


def config_case(cli, work, number, base, edit, code, fragment):
    folder = os.path.join(work, f"configs_{number}")
    os.makedirs(folder)
    path = os.path.join(folder, "case.yaml")
    with open(path, "wb") as f:
        f.write(edited_text(base, edit, folder))
    out = os.path.join(folder, "out")
    return run(cli, ["run", path, "-o", out], out, code, fragment,
               f"configs.txt:{number} ({base}: {edit[:60]})")


def prepare_log(cli, work):
    """The valid log every log case breaks: a shortened excite_ideal run."""
    folder = os.path.join(work, "log_base")
    os.makedirs(folder)
    with open(os.path.join(CONFIGS, "excite_ideal.yaml")) as f:
        doc = yaml.safe_load(f)
    doc["name"], doc["duration"] = "base", 4.0
    path = os.path.join(folder, "base.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(doc, f, sort_keys=False)
    subprocess.run([cli, "run", path, "-o", folder], check=True, capture_output=True)
    return os.path.join(folder, "base.h5")


def break_log(path, op):
    """Applies one operation of logs.txt to the HDF5 file at `path`."""
    name, _, arg = op.partition(" ")
    if name == "truncate":
        with open(path, "r+b") as f:
            f.truncate(int(arg))
    elif name == "bytes":
        with open(path, "wb") as f:
            f.write(arg.encode("latin-1").decode("unicode_escape").encode("latin-1"))
    else:
        with h5py.File(path, "r+") as f:
            if name == "delete":
                del f[arg]
            elif name == "replace":  # replace DATASET EXPR (numpy, of x: the old data)
                dataset, expr = arg.split(" ", 1)
                x = f[dataset][()]
                value = eval(expr, {"np": np, "x": x})
                del f[dataset]
                f[dataset] = value
            elif name == "create":  # create DATASET EXPR (numpy, of n: the number of samples)
                dataset, expr = arg.split(" ", 1)
                f[dataset] = eval(expr, {"np": np, "n": f["/time"].shape[0]})
            elif name == "attr":  # attr NAME VALUE (a root string attribute)
                key, value = arg.split(" ", 1)
                f.attrs[key] = value
            elif name == "group":  # group PATH: the dataset becomes an empty group
                del f[arg]
                f.create_group(arg)
            else:
                raise ValueError(f"unknown log operation '{name}'")


def log_case(cli, work, number, base, op, code, fragment):
    folder = os.path.join(work, f"logs_{number}")
    os.makedirs(folder)
    path = os.path.join(folder, "log.h5")
    shutil.copy(BASES["log"], path)
    break_log(path, op)
    out = os.path.join(folder, "out")
    model = os.path.join(ROOT, "data", "lab_arm", "nominal.yaml")
    return run(cli, ["fit", path, "--model", model, "-o", os.path.join(out, "fit")], out, code,
               fragment,
               f"logs.txt:{number} ({op[:60]})")


LAB_ARM = os.path.join(ROOT, "data", "lab_arm")


def csv_case(cli, work, number, base, op, code, fragment):
    """base: lab_arm (data/lab_arm/session.csv, its first 1500 lines, and map.yaml)."""
    folder = os.path.join(work, f"csvs_{number}")
    os.makedirs(folder)
    with open(os.path.join(LAB_ARM, "session.csv")) as f:
        lines = f.read().splitlines()[:1500]
    with open(os.path.join(LAB_ARM, "map.yaml")) as f:
        map_doc = yaml.safe_load(f)
    name, _, arg = op.partition(" ")
    header = lines[0].split(",")
    if name == "cell":  # cell ROW COLUMN VALUE (ROW counts data rows from 1)
        row, column, value = arg.split(" ", 2)
        cells = lines[int(row)].split(",")
        cells[header.index(column)] = value
        lines[int(row)] = ",".join(cells)
    elif name == "line":  # line ROW TEXT (0: the header)
        row, text = arg.split(" ", 1)
        lines[int(row)] = text.encode("latin-1").decode("unicode_escape")
    elif name == "drop-column":
        i = header.index(arg)
        lines = [",".join(c for k, c in enumerate(l.split(",")) if k != i) for l in lines]
    elif name == "keep":  # keep N lines
        lines = lines[:int(arg)]
    elif name == "append":
        lines.append(arg.encode("latin-1").decode("unicode_escape"))
    elif name == "text":  # the whole CSV
        lines = [arg.encode("latin-1").decode("unicode_escape")]
    elif name == "map":  # map KEY = YAML / map KEY -
        apply_edit(map_doc, arg)
    else:
        raise ValueError(f"unknown csv operation '{name}'")
    csv_path = os.path.join(folder, "session.csv")
    with open(csv_path, "w", newline="") as f:
        f.write("\n".join(lines) + ("\n" if lines and lines[-1] else ""))
    map_path = os.path.join(folder, "map.yaml")
    with open(map_path, "w") as f:
        yaml.safe_dump(map_doc, f, sort_keys=False)
    out = os.path.join(folder, "out")
    return run(cli, ["import", csv_path, "--map", map_path, "-o", os.path.join(out, "log.h5")],
               out, code, fragment, f"csvs.txt:{number} ({op[:60]})")


def sweep_case(cli, work, number, base, edit, code, fragment):
    """base: mpi_small (tests/experiments/sweeps/), its base config made absolute."""
    folder = os.path.join(work, f"sweeps_{number}")
    os.makedirs(folder)
    path = os.path.join(folder, "sweep.yaml")
    if edit.startswith("text: "):  # {CONFIGS} stands for experiments/configs
        text = edited_text(base, edit, folder).replace(b"{CONFIGS}", CONFIGS.encode())
    else:
        with open(os.path.join(ROOT, "tests", "experiments", "sweeps", base + ".yaml")) as f:
            doc = yaml.safe_load(f)
        doc["base"] = os.path.join(CONFIGS, "fig5a_realistic.yaml")
        apply_edit(doc, edit)
        text = yaml.safe_dump(doc, sort_keys=False).encode()
    with open(path, "wb") as f:
        f.write(text)
    out = os.path.join(folder, "out")
    return run(cli, ["sweep", path, "-o", out], out, code, fragment,
               f"sweeps.txt:{number} ({edit[:60]})")


BASES = {}
KINDS = {"configs": config_case, "logs": log_case, "csvs": csv_case, "sweeps": sweep_case}


def main():
    cli, corpus, work = sys.argv[1:4]
    kinds = sys.argv[4:] or list(KINDS)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    if "logs" in kinds:
        BASES["log"] = prepare_log(cli, work)
    failures, total = [], 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        futures = []
        for kind in kinds:
            for case in cases(os.path.join(corpus, kind + ".txt")):
                futures.append(pool.submit(KINDS[kind], cli, work, *case))
        for f in futures:
            total += 1
            if f.result():
                failures.append(f.result())
    print(f"{total} cases, {len(failures)} failing")
    if failures:
        sys.exit("\n".join(failures))


if __name__ == "__main__":
    main()
