"""videt.Rectifier: a raw pair rectified from its CALIB.json matches as `videt stereo --calibration`."""
import os
import pathlib

import numpy as np
import pytest

import videt
from conftest import run_cli

SOURCE = pathlib.Path(os.environ.get("VIDET_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
CALIBRATION = SOURCE / "fuzz" / "seeds" / "calibration" / "opencv-sample.json"


def test_rectified_maps_and_depth_equal_the_commands(cli, data_dir, tmp_path):
    sample = data_dir / "calibration" / "opencv-stereo-sample"
    left_path, right_path = sample / "left01.jpg", sample / "right01.jpg"
    run_cli(cli, "stereo", left_path, right_path, "--calibration", CALIBRATION, "--max-disparity", 48,
            "-o", tmp_path / "cli.pfm", "--depth", tmp_path / "cli_depth.pfm")
    rectifier = videt.Rectifier(str(CALIBRATION))
    left, right = rectifier.rectify(videt.read_image(str(left_path), gray=True),
                                    videt.read_image(str(right_path), gray=True))
    assert left.shape == (rectifier.height, rectifier.width) and left.dtype == np.uint8
    disparity = videt.StereoMatcher(rectifier.width, rectifier.height, max_disparity=48).match(left, right)
    videt.write_pfm(str(tmp_path / "py.pfm"), disparity)
    assert (tmp_path / "py.pfm").read_bytes() == (tmp_path / "cli.pfm").read_bytes()
    np.testing.assert_array_equal(rectifier.depth(disparity), videt.read_pfm(str(tmp_path / "cli_depth.pfm")))
    assert rectifier.focal_baseline_px_mm == pytest.approx(rectifier.focal_px * rectifier.baseline_mm)
    colour, _ = rectifier.rectify(videt.read_image(str(left_path)), videt.read_image(str(right_path)))
    assert colour.shape[:2] == left.shape


def test_a_bad_calibration_is_named(tmp_path):
    bad = tmp_path / "calib.json"
    bad.write_text("{}")
    with pytest.raises(videt.Error, match=str(bad)):
        videt.Rectifier(str(bad))
    rectifier = videt.Rectifier(str(CALIBRATION))
    with pytest.raises(videt.Error, match="opencv-sample.json"):
        rectifier.rectify(np.zeros((10, 10), np.uint8), np.zeros((10, 10), np.uint8))
