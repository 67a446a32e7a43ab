"""videt.run: a live session on its own thread with a callback per frame."""
import threading
import time

import numpy as np
import pytest

import videt


def test_every_frame_reaches_the_callback_on_the_simulated_clock():
    frames = []
    threads = set()

    def on_frame(frame):  # slower than the pipeline makes frames: it must wait for this
        threads.add(threading.get_ident())
        frames.append((frame["index"], frame["capture_s"], frame["disparity"], frame["left"], frame["relief"]))
        time.sleep(0.03)

    session = videt.run("synthetic:person", seconds=1.0, simulated=True, fps=10, synthetic_size=(160, 120),
                        max_disparity=15, on_frame=on_frame)
    assert isinstance(session, videt.LiveSession)
    result = session.result()
    assert not session.running
    metrics = result["metrics"]
    assert metrics["clock"] == "simulated" and metrics["end_reason"] == "time"
    assert len(frames) == metrics["frames"] == result["frames_delivered"] == 10
    assert result["frames_skipped"] == 0
    assert [f[0] for f in frames] == list(range(10))
    assert threading.get_ident() not in threads
    index, capture_s, disparity, left, relief = frames[-1]
    assert capture_s == pytest.approx(0.9)
    assert disparity.shape == (120, 160) and disparity.dtype == np.float32
    assert left.shape == (120, 160) and left.dtype == np.uint8
    np.testing.assert_array_equal(disparity, result["last_disparity"])
    assert relief.stats["triangles"] == result["last_relief"].stats["triangles"] > 0
    assert result["last_ground_truth"].shape == (120, 160)


def test_a_callbacks_exception_ends_the_run_and_is_raised():
    seen = []

    def on_frame(frame):
        seen.append(frame["index"])
        if frame["index"] == 2:
            raise KeyError("enough")

    session = videt.run(seconds=5.0, simulated=True, synthetic_size=(160, 120), max_disparity=15, on_frame=on_frame)
    with pytest.raises(KeyError, match="enough"):
        session.result()
    assert seen == [0, 1, 2]


def test_stop_and_bad_options():
    session = videt.run(seconds=30.0, simulated=True, synthetic_size=(160, 120), max_disparity=15,
                        on_frame=lambda frame: session.stop() if frame["index"] == 1 else None)
    assert session.join(60.0)
    assert session.result()["metrics"]["end_reason"] == "interrupted"
    with pytest.raises(videt.ParameterError, match="^--seconds: "):
        videt.run(seconds=-1.0, simulated=True).result()
    with pytest.raises(videt.Error, match="^--source: |nosuch"):
        videt.run("nosuch:thing")
