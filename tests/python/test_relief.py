"""videt.ReliefModel: its grid as arrays, and every exporter (the files `videt relief` writes)."""
import numpy as np
import pytest

import videt
from conftest import run_cli


@pytest.fixture(scope="module")
def disparity(data_dir):
    return videt.read_disparity(str(data_dir / "stereo" / "tsukuba" / "gt.png"), 16)


def test_grid_arrays(disparity):
    model = videt.ReliefModel(disparity, step=4, width_mm=120, height_mm=20)
    rows, columns = model.rows, model.columns
    assert (rows, columns) == (72, 96)
    assert model.heights.shape == (rows, columns) and model.heights.dtype == np.float32
    assert model.disparities.shape == (rows, columns)
    v, t = model.vertices, model.triangles
    assert v.shape == (rows * columns, 3) and v.dtype == np.float64
    assert t.dtype == np.int32 and t.shape == (model.stats["triangles"], 3)
    np.testing.assert_array_equal(v[:, 2].reshape(rows, columns), model.heights.astype(np.float64))
    assert v[:, 0].max() == pytest.approx(model.extent_mm[0]) and v[:, 1].max() == pytest.approx(model.extent_mm[1])
    # Counter-clockwise seen from +z: every face normal points up.
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    assert (np.cross(b - a, c - a)[:, 2] > 0).all()
    assert np.nanmax(model.heights) == pytest.approx(20.0)
    x, y = 0.5 * model.spacing_mm, model.extent_mm[1] - 0.5 * model.spacing_mm
    assert model.height_at(x, y) == pytest.approx(model.heights[:2, :2].mean(), abs=1.0)
    assert model.height_at(-5.0, 0.0) is None


def test_dropped_cells(disparity):
    model = videt.ReliefModel(disparity, step=4, invalid="drop")
    assert model.stats["dropped_cells"] > 0
    assert np.isnan(model.heights).any()
    assert model.triangles.shape[0] == model.stats["triangles"]
    with pytest.raises(videt.ParameterError, match="^--invalid: 'keep' is not fill or drop$"):
        videt.ReliefModel(disparity, invalid="keep")
    with pytest.raises(videt.ParameterError, match="^--step: "):
        videt.ReliefModel(disparity, step=0)


@pytest.mark.parametrize("extension", ["wrl", "glb", "ply", "obj", "stl"])
def test_every_exporter_writes_the_commands_files(cli, data_dir, tmp_path, disparity, extension):
    gt = data_dir / "stereo" / "tsukuba" / "gt.png"
    texture = data_dir / "stereo" / "tsukuba" / "left.png"
    (tmp_path / "cli").mkdir()
    (tmp_path / "py").mkdir()
    run_cli(cli, "relief", gt, "--disparity-scale", 16, "--step", 2, "--texture", texture, "-o",
            tmp_path / "cli" / f"model.{extension}")
    model = videt.ReliefModel(disparity, step=2)
    summary = model.export(str(tmp_path / "py" / f"model.{extension}"), texture=videt.read_image(str(texture)))
    assert summary["format"] == extension and summary["files"][-1].endswith(f"model.{extension}")
    written = sorted(p.name for p in (tmp_path / "py").iterdir())
    assert written == sorted(p.name for p in (tmp_path / "cli").iterdir())
    for name in written:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_load_reads_a_saved_model(tmp_path, disparity):
    model = videt.ReliefModel(disparity, step=4)
    model.export(str(tmp_path / "m.ply"))
    loaded = videt.ReliefModel.load(str(tmp_path / "m.ply"))
    assert loaded.stats["triangles"] == model.stats["triangles"]
    with pytest.raises(videt.Error, match="model.stl"):
        model.export(str(tmp_path / "no-such-dir" / "model.stl"))
