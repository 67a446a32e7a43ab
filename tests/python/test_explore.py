"""videt.explore: the trace as a dict of arrays, the same run as `videt explore`."""
import csv
import json

import numpy as np
import pytest

import videt
from conftest import cli_error, run_cli


def test_trace_equals_the_commands(cli, data_dir, tmp_path):
    gt = data_dir / "stereo" / "tsukuba" / "gt.png"
    cli_trace = tmp_path / "cli.csv"
    done = run_cli(cli, "explore", gt, "--disparity-scale", 16, "--seconds", 1.5, "--seed", 3, "--speed-mm-s", 80,
                   "--trace", cli_trace, "--json")
    py_trace = tmp_path / "py.csv"
    result = videt.explore(str(gt), disparity_scale=16, seconds=1.5, seed=3, speed_mm_s=80, trace=str(py_trace))
    assert py_trace.read_bytes() == cli_trace.read_bytes()
    with open(cli_trace) as f:
        rows = list(csv.reader(f))
    header, values = rows[0], np.array(rows[1:], dtype=np.float64)
    columns = [k for k in result if k not in ("metrics", "device", "wires")]
    assert columns == header
    for k, name in enumerate(header):
        column = result[name]
        assert column.shape == (len(values),)
        if name in ("contact", "safety_hold", "steered"):
            assert column.dtype == np.bool_
        np.testing.assert_allclose(column.astype(np.float64), values[:, k], rtol=1e-5, atol=1e-6, err_msg=name)
    cli_metrics = json.loads(done.stdout)
    assert result["metrics"]["ticks"] == cli_metrics["ticks"] == len(values)
    assert result["metrics"]["rms_z_minus_surface_in_contact_mm"] == cli_metrics["rms_z_minus_surface_in_contact_mm"]
    assert result["device"] == "three-wire" and result["wires"] == 3
    assert result["contact"].any()


def test_explore_a_model_and_every_other_tick(data_dir):
    disparity = videt.read_disparity(str(data_dir / "stereo" / "tsukuba" / "gt.png"), 16)
    model = videt.ReliefModel(disparity, step=2)
    result = videt.explore(model, seconds=1.0, every_ticks=2, path="line:20,60,140,60", device="four-wire")
    assert result["wires"] == 4 and "tension_4_n" in result
    assert len(result["t_s"]) == result["metrics"]["ticks"] // 2
    assert np.all(np.diff(result["t_s"]) > 0)


def test_bad_options_raise_the_commands_message(cli, data_dir, tmp_path):
    gt = data_dir / "stereo" / "tsukuba" / "gt.png"
    expected = cli_error(cli, "explore", gt, "--disparity-scale", 16, "--seconds", -1, "--trace", tmp_path / "t.csv")
    with pytest.raises(videt.ParameterError) as caught:
        videt.explore(str(gt), disparity_scale=16, seconds=-1)
    assert str(caught.value) == expected
    with pytest.raises(videt.Error, match="^--path: "):
        videt.explore(str(gt), disparity_scale=16, path="line:1,2")


def test_a_path_outside_the_workspace_is_the_commands_message(cli, data_dir, tmp_path):
    # The same check lays the path for both (haptics::path_in_workspace): the same line, naming
    # --path for a path of the user's own and the flag that sized the relief for the raster.
    gt = data_dir / "stereo" / "tsukuba" / "gt.png"
    for path, extra in (("line:10,10,400,10", []), ("raster", ["--width-mm", 300])):
        expected = cli_error(cli, "explore", gt, "--disparity-scale", 16, "--path", path, *extra,
                             "--seconds", 1, "--trace", tmp_path / "t.csv")
        kwargs = {"width_mm": 300.0} if extra else {}
        with pytest.raises(videt.Error) as caught:
            videt.explore(str(gt), disparity_scale=16, path=path, seconds=1.0, **kwargs)
        assert str(caught.value) == expected
        assert expected.startswith("--path: " if path != "raster" else "--width-mm: ")
