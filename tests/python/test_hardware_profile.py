"""The calibrated hardware profile (experiments/configs/hardware_*.yaml, docs/hardware_profile.md)
against the paper's measured numbers, which nobody here computed: the four steady-state errors
within ±30% with the load raising both, and the point-to-point scatter of the passive joint within
a factor 2 of 1.7e-4 rad. Seeds as the calibration averaged them."""
import os

import numpy as np
import pytest
import yaml

import passivearm as pa

PAPER = {("fig5a", 0.0): 0.14, ("fig5a", 0.5): 0.24, ("fig5b", 0.0): 0.08, ("fig5b", 0.5): 0.18}


def load(configs, name):
    with open(os.path.join(configs, f"hardware_{name}.yaml")) as f:
        return yaml.safe_load(f)


def step_error(configs, name, tip):
    e = []
    for seed in range(1, 6):
        c = load(configs, name)
        c["plant"]["tip_mass"] = tip
        c["seed"] = seed
        r = pa.run(c)
        assert r.status == "ok", r.message
        e.append(1e3 * r.metrics["steady_state_error_true"][0])
    return np.mean(e)


def test_the_four_step_errors_are_the_papers_within_30_percent(configs):
    got = {key: step_error(configs, *key) for key in PAPER}
    for key, paper in PAPER.items():
        assert got[key] == pytest.approx(paper, rel=0.3), (key, got)
    assert got[("fig5a", 0.5)] > got[("fig5a", 0.0)]  # the load raises the error, as measured
    assert got[("fig5b", 0.5)] > got[("fig5b", 0.0)]


def test_point_to_point_scatter_is_the_papers_within_a_factor_two(configs):
    goal = load(configs, "fig2_ptp")["controller"]["goal"][1]
    e = []
    for seed in range(1, 11):
        c = load(configs, "fig2_ptp")
        c["seed"] = seed
        e.append(pa.run(c).datasets["/state/q"][-1, 1] - goal)
    std = np.std(e, ddof=1)
    assert 1.7e-4 / 2 <= std <= 1.7e-4 * 2, std
