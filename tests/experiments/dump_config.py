#!/usr/bin/python3
"""`run --dump-config` prints every shipped config fully resolved, runs and writes nothing, and
its output read back resolves to itself; a bad config is exit 2.

Usage: dump_config.py PASSIVEARM_CLI CONFIG_DIR BAD_CONFIG WORK_DIR
"""
import glob
import os
import shutil
import subprocess
import sys

import yaml


def main():
    cli, config_dir, bad, work = (os.path.abspath(a) for a in sys.argv[1:5])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    problems = []
    configs = sorted(glob.glob(os.path.join(config_dir, "*.yaml")))
    for config in configs:
        name = os.path.basename(config)
        p = subprocess.run([cli, "run", "--dump-config", config], capture_output=True, text=True,
                           cwd=work)
        if p.returncode != 0:
            problems.append(f"{name}: exit {p.returncode}: {p.stderr.strip()}")
            continue
        doc = yaml.safe_load(p.stdout)
        # Defaults are filled in: keys the file does not write are there.
        for section, key in [("controller", "max_joint_acceleration"), ("plant", "max_steps"),
                             ("sensors", "velocity_cutoff"), (None, "sample_time")]:
            where = doc.get(section, {}) if section else doc
            if key not in where:
                problems.append(f"{name}: no {section or 'top-level'} key {key} in the dump")
        again = os.path.join(work, name)
        with open(again, "w") as f:
            f.write(p.stdout)
        q = subprocess.run([cli, "run", "--dump-config", again], capture_output=True, text=True,
                           cwd=work)
        if q.returncode != 0 or q.stdout != p.stdout:
            problems.append(f"{name}: the dump does not resolve to itself ({q.stderr.strip()})")
    left = [n for n in os.listdir(work) if not n.endswith(".yaml")]
    if left:
        problems.append(f"--dump-config wrote {left}")
    p = subprocess.run([cli, "run", "--dump-config", bad], capture_output=True, text=True, cwd=work)
    if p.returncode != 2:
        problems.append(f"a bad config: exit {p.returncode}, expected 2")
    if problems:
        sys.exit("\n".join(problems))
    print(f"{len(configs)} configs dumped, each resolving to itself")


if __name__ == "__main__":
    main()
