"""Middlebury scoring from Python: the scores `videt eval --json` gives."""
import json

import numpy as np
import pytest

import videt
from conftest import gray_pair, run_cli


def test_scores_equal_the_commands(cli, data_dir, tmp_path):
    scene = videt.read_scene(str(data_dir / "stereo" / "tsukuba"))
    assert scene["name"] == "tsukuba" and scene["gt_scale"] == 16 and scene["masks"] == ["all", "nonocc", "disc"]
    left, right = gray_pair(data_dir, "tsukuba")
    estimate = videt.StereoMatcher(left.shape[1], left.shape[0], max_disparity=scene["max_disparity"] + 1).match(left, right)
    videt.write_pfm(str(tmp_path / "d.pfm"), estimate)
    folder = data_dir / "stereo" / "tsukuba"
    done = run_cli(cli, "eval", tmp_path / "d.pfm", folder / "gt.png", "--gt-scale", 16, "--masks", folder, "--json")
    expected = json.loads(done.stdout)["regions"]
    assert videt.evaluate(estimate, str(folder / "gt.png"), gt_scale=16, masks=str(folder)) == expected
    assert videt.evaluate(estimate, str(folder)) == expected


def test_ground_truth_as_an_array():
    gt = np.full((4, 5), 3.0, np.float32)
    gt[0, 0] = np.inf
    estimate = gt.copy()
    estimate[1, 1] = 5.0
    estimate[2, 2] = np.nan
    scores = videt.evaluate(estimate, gt)
    assert list(scores) == ["all"]
    assert scores["all"]["scored_pixels"] == 19 and scores["all"]["valid_pixels"] == 18
    assert scores["all"]["bad_percent"]["1"] == pytest.approx(100 * 2 / 19)
    with pytest.raises(videt.Error, match="size"):
        videt.evaluate(estimate[:, 1:].copy(), gt)
    with pytest.raises(videt.ParameterError, match="^--gt-scale: "):
        videt.evaluate(estimate, "gt.png")
