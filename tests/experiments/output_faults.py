#!/usr/bin/python3
"""Outputs that cannot be written: a read-only folder and a full disk, for run, sweep, import
and fit. Each must end with exit 2 (refused before any work) or 1 (the write failed), a message
naming the place, and no partial file: every .h5 left is complete, no temporary remains.

Usage: output_faults.py PASSIVEARM_CLI SOURCE_DIR WORK_DIR

A read-only folder is mode 0555 (the commands run as `nobody` when the test runs as root, who
may write anywhere). A full disk is a file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored): a write
past the limit (below each command's output: 100 kB, 2 kB for fit) fails with EFBIG as it would
with ENOSPC, without a loop-mounted filesystem.
"""
import os
import resource
import shutil
import signal
import stat
import subprocess
import sys

from h5_checks import readable


def as_nobody():
    if os.geteuid() == 0:
        os.setgid(65534)
        os.setuid(65534)


def full_disk(limit):
    def prepare():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return prepare


def main():
    cli, source, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    os.chmod(work, 0o755)
    configs = os.path.join(source, "experiments", "configs")
    # Inputs every command needs, made normally: a log to fit, a CSV to import.
    logs = os.path.join(work, "inputs")
    subprocess.run([cli, "run", os.path.join(configs, "excite_ideal.yaml"), "-o", logs],
                   check=True, capture_output=True)
    for root, dirs, files in os.walk(work):
        for name in dirs + files:
            os.chmod(os.path.join(root, name), 0o755)
    log = os.path.join(logs, "excite_ideal.h5")
    lab = os.path.join(source, "data", "lab_arm")
    commands = {
        "run": lambda out: [cli, "run", os.path.join(configs, "excite_realistic.yaml"), "-o", out],
        "sweep": lambda out: [cli, "sweep", os.path.join(source, "tests", "experiments", "sweeps",
                                                         "mpi_small.yaml"), "-o", out],
        "import": lambda out: [cli, "import", os.path.join(lab, "session.csv"), "--map",
                               os.path.join(lab, "map.yaml"), "-o", os.path.join(out, "log.h5")],
        "fit": lambda out: [cli, "fit", log, "--model", os.path.join(lab, "nominal.yaml"), "-o",
                            os.path.join(out, "fit")],
    }
    problems, cases = [], 0
    for fault, prepare, codes, says in [
            ("read-only folder", as_nobody, (2,), "expected a folder files can be written to"),
            ("full disk", None, (1,), "File too large")]:
        for name, command in commands.items():
            cases += 1
            out = os.path.join(work, f"{fault.replace(' ', '_')}_{name}")
            os.makedirs(out)
            if fault == "read-only folder":
                os.chmod(out, stat.S_IRUSR | stat.S_IXUSR | stat.S_IRGRP | stat.S_IXGRP |
                         stat.S_IROTH | stat.S_IXOTH)
            if fault == "full disk":
                prepare = full_disk(2_000 if name == "fit" else 100_000)
            p = subprocess.run(command(out), preexec_fn=prepare, capture_output=True, text=True,
                               timeout=300)
            label = f"{fault}, {name}"
            if p.returncode not in codes:
                problems.append(f"{label}: exit {p.returncode}, expected {codes}: "
                                f"{p.stderr.strip()[-300:]}")
            if says not in p.stdout + p.stderr:
                problems.append(f"{label}: no '{says}' in {(p.stdout + p.stderr).strip()[-300:]}")
            for entry in os.listdir(out):
                path = os.path.join(out, entry)
                if ".tmp." in entry:
                    problems.append(f"{label}: temporary left: {entry}")
                elif entry.endswith(".h5") and not readable(path):
                    problems.append(f"{label}: incomplete {entry}")
                elif fault == "full disk" and name != "sweep":
                    problems.append(f"{label}: {entry} written although the write failed")
    if problems:
        sys.exit("\n".join(problems))
    print(f"{cases} commands on a read-only folder and a full disk: a message, no partial file")


if __name__ == "__main__":
    main()
