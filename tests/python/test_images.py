"""Images and maps as NumPy arrays: no copy out of the library, checked inputs into it, the
files byte-equal to the command's."""
import sys

import numpy as np
import pytest

import videt
from conftest import cli_error


def test_read_image_hands_over_its_pixels_without_a_copy(data_dir):
    left = videt.read_image(str(data_dir / "stereo" / "teddy" / "left.png"))
    assert left.dtype == np.uint8 and left.ndim == 3 and left.shape[2] == 3
    assert left.flags["C_CONTIGUOUS"]
    assert not left.flags["OWNDATA"]  # the pixels are the decoded image's, owned by the array's base
    assert type(left.base).__name__ == "PyCapsule"
    assert sys.getrefcount(left) == 2  # (the name and the call's argument)


def test_gray_is_the_luma_of_the_colour_image(data_dir):
    path = str(data_dir / "stereo" / "teddy" / "left.png")
    rgb = videt.read_image(path).astype(np.int32)
    expected = (77 * rgb[..., 0] + 150 * rgb[..., 1] + 29 * rgb[..., 2] + 128) >> 8
    gray = videt.read_image(path, gray=True)
    assert gray.shape == rgb.shape[:2]
    np.testing.assert_array_equal(gray, expected.astype(np.uint8))
    np.testing.assert_array_equal(videt.to_gray(rgb.astype(np.uint8)), gray)


@pytest.mark.parametrize("name,dtype", [("a.png", np.uint8), ("a.png", np.uint16), ("a.pgm", np.uint8),
                                        ("a.ppm", np.uint16), ("a.pfm", np.float32)])
def test_images_round_trip(tmp_path, name, dtype):
    rng = np.random.default_rng(7)
    shape = (5, 7, 3) if name.endswith((".ppm", ".pfm")) else (5, 7)
    image = (rng.random(shape) * 1000).astype(dtype)
    path = str(tmp_path / name)
    videt.write_image(path, image)
    back = videt.read_pfm(path) if name.endswith(".pfm") else videt.read_image(path)
    assert back.dtype == dtype
    np.testing.assert_array_equal(back, image)


def test_pfm_keeps_inf_and_reads_rows_top_down(tmp_path):
    m = np.arange(12, dtype=np.float32).reshape(3, 4)
    m[1, 2] = np.inf
    path = str(tmp_path / "m.pfm")
    videt.write_pfm(path, m)
    np.testing.assert_array_equal(videt.read_pfm(path), m)
    np.testing.assert_array_equal(videt.read_disparity(path), m)
    raw = open(path, "rb").read()
    assert raw.startswith(b"Pf\n4 3\n-1")


def test_bad_arrays_are_refused_with_type_and_value_errors(tmp_path):
    path = str(tmp_path / "x.pfm")
    with pytest.raises(TypeError, match="image: must have dtype float32, not float64"):
        videt.write_pfm(path, np.zeros((4, 4)))
    with pytest.raises(TypeError, match="incompatible function arguments"):  # (pybind11: not an array)
        videt.write_pfm(path, [[1.0]])
    with pytest.raises(ValueError, match="image: must be a 2-D array"):
        videt.write_pfm(path, np.zeros((2, 2, 2, 2), np.float32))
    with pytest.raises(ValueError, match="C-contiguous"):
        videt.write_pfm(path, np.zeros((4, 8), np.float32)[:, ::2])
    assert not (tmp_path / "x.pfm").exists()


def test_a_missing_file_raises_the_commands_message(cli, tmp_path):
    missing = str(tmp_path / "missing.png")
    expected = cli_error(cli, "stereo", missing, missing, "-o", tmp_path / "out.pfm")
    with pytest.raises(videt.Error) as caught:
        videt.read_image(missing)
    assert str(caught.value) == expected
    assert isinstance(caught.value, RuntimeError)
    with pytest.raises(videt.Error, match="missing.pfm: cannot open"):
        videt.read_pfm(str(tmp_path / "missing.pfm"))
    with pytest.raises(videt.Error, match="unknown image extension"):
        videt.write_image(str(tmp_path / "x.bmp"), np.zeros((2, 2), np.uint8))
