#!/usr/bin/python3
"""No option default is written twice.

Usage: defaults_once.py SOURCE_DIR

Every in-class default with a literal (`double pole = 10.0;`) in experiments/config.hpp is
compared with those of the library's Options structs (core, identification, adaptive): a field
of the same name with a literal default in both is a default written twice, unless it is in
ALLOWED with the reason why the two are different defaults. A config field that feeds a library
field takes its default by reference instead (`= LoopOptions{}.sample_time`).
"""
import glob
import os
import re
import sys

# name -> why the config's default is its own
ALLOWED = {
    "type": "a different choice in each struct (controller type, profile type, event type)",
    "tip_mass": "plant.tip_mass is a payload added to the robot's own tip_mass",
    "time": "the time of a brake phase, event or profile; no library field",
    "goal": "a profile's goal value; the point-to-point goal is a list",
    "mass": "an event's added payload, not a link's mass",
    "max_velocity": "a trapezoidal profile's limit, not base_parameters' sampling bound",
    "max_acceleration": "a trapezoidal profile's limit, not base_parameters' sampling bound",
}

DEFAULT = re.compile(
    r"^\s*(?:const\s+)?[\w:<>, ]+?\s+(\w+)\s*=\s*(-?[0-9][0-9.eE+-]*|true|false|\"[^\"]*\")\s*;")


def defaults(path):
    out = {}
    for number, line in enumerate(open(path, encoding="utf-8"), 1):
        m = DEFAULT.match(line)
        if m:
            out.setdefault(m.group(1), []).append((path, number, m.group(2)))
    return out


def main():
    root = sys.argv[1]
    config = defaults(os.path.join(root, "experiments/include/passivearm/experiments/config.hpp"))
    library = {}
    for pattern in ("core/*/include/**/*.hpp", "identification/include/**/*.hpp",
                    "adaptive/include/**/*.hpp"):
        for path in glob.glob(os.path.join(root, pattern), recursive=True):
            for name, places in defaults(path).items():
                library.setdefault(name, []).extend(places)
    twice = []
    for name, places in sorted(config.items()):
        if name in library and name not in ALLOWED:
            for path, number, value in places:
                lib = ", ".join(f"{os.path.relpath(p, root)}:{n} ({v})" for p, n, v in library[name])
                twice.append(f"{os.path.relpath(path, root)}:{number}: {name} = {value}; also {lib}")
    if twice:
        sys.exit("defaults written twice (take the library's by reference):\n  " +
                 "\n  ".join(twice))
    print(f"{sum(len(v) for v in config.values())} literal defaults in config.hpp, none written twice")


main()
