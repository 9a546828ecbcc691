"""run(): the same file as `passivearm run` dataset by dataset, from a path, YAML text or a dict;
bad configs raise ConfigError with the key and the line."""
import os
import subprocess

import numpy as np
import pytest
import yaml

import passivearm as pa
from h5_compare import differences


@pytest.mark.parametrize("name", ["fig5a_ideal", "fig2_ptp_realistic", "adaptive_tipload_start",
                                  "singular_crossing_switch"])
def test_run_writes_the_clis_file(cli, configs, tmp_path, name):
    config = os.path.join(configs, name + ".yaml")
    subprocess.run([cli, "run", config, "-o", str(tmp_path / "cli")], check=True,
                   capture_output=True)
    result = pa.run(config)
    result.write(str(tmp_path / "py.h5"))
    assert differences(str(tmp_path / "cli" / (name + ".h5")), str(tmp_path / "py.h5")) == []
    assert result.status == "ok"
    d = result.datasets
    # The binding lists every per-sample dataset the file has (the two lists cannot drift apart).
    import h5py
    with h5py.File(tmp_path / "py.h5", "r") as f:
        in_file = set()
        f.visititems(lambda k, o: in_file.add("/" + k) if isinstance(o, h5py.Dataset) else None)
    per_sample = {k for k in in_file if not k.startswith(("/metrics/", "/phases/"))
                  and k != "/adaptation/truth"}
    assert set(d) == per_sample
    assert d["/time"].shape == (result.samples,)
    assert d["/operational/p"].shape[1] == len(result.coordinates)


def test_text_and_dict_give_the_files_result(configs):
    path = os.path.join(configs, "fig5b_ideal.yaml")
    with open(path) as f:
        text = f.read()
    a, b, c = pa.run(path), pa.run(text), pa.run(yaml.safe_load(text))
    for other in (b, c):
        for key, value in a.datasets.items():
            assert np.array_equal(value, other.datasets[key], equal_nan=True), key


def test_a_dict_may_hold_numpy_numbers(configs):
    # Values computed with numpy (a search, a sweep in a notebook) go in as they are.
    with open(os.path.join(configs, "fig5a_ideal.yaml")) as f:
        c = yaml.safe_load(f)
    c["duration"] = 0.5
    plain = pa.run(c)
    c["controller"]["pole"] = np.float64(c["controller"]["pole"])
    c["initial"]["tip"] = np.array(c["initial"]["tip"])
    c["seed"] = np.int64(1)
    assert np.array_equal(pa.run(c).datasets["/state/q"], plain.datasets["/state/q"])


def test_metrics_match_the_datasets(configs):
    r = pa.run(os.path.join(configs, "fig5a_ideal.yaml"))
    d, m = r.datasets, r.metrics
    t = d["/time"]
    window = t >= t[-1] - 0.5 - 1e-12
    c = d["/reference/coordinate"][-1, 0]
    err = np.abs(d["/reference/p"][window, 0] - d["/operational/p"][window, c])
    assert m["steady_state_error_true"][0] == pytest.approx(err.mean(), rel=1e-12)
    assert m["max_abs_torque"][0] == np.abs(d["/control/tau"][:, 0]).max()


def test_bad_config_raises_config_error_with_key_and_line(source_dir):
    bad = os.path.join(source_dir, "tests", "experiments", "bad_configs", "11_negative_pole.yaml")
    with open(bad) as f:
        line = next(k + 1 for k, l in enumerate(f) if l.strip().startswith("pole:"))
    with pytest.raises(pa.ConfigError) as e:
        pa.run(bad)
    assert e.value.key == "controller.pole"
    assert e.value.file == bad and e.value.line == line
    assert "expected" in str(e.value)
    assert isinstance(e.value, ValueError)
    with pytest.raises(pa.ConfigError, match="unknown|expected"):
        pa.run({"name": "x", "robot": {"preset": "paper_arm"}, "no_such_key": 1})
    with pytest.raises(TypeError):
        pa.run(42)


def test_write_refuses_an_existing_file(configs, tmp_path):
    r = pa.run(os.path.join(configs, "fig5a_ideal.yaml"))
    r.write(str(tmp_path / "a.h5"))
    with pytest.raises(ValueError, match="expected a new file"):
        r.write(str(tmp_path / "a.h5"))
    r.write(str(tmp_path / "a.h5"), overwrite=True)
