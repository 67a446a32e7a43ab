"""videt.run on the real clock: the video thread never waits for a busy callback, the frames it
had no time for are counted (CTest gives this test one of the two CPU slots: a real-time loop)."""
import time

import videt


def test_a_busy_callback_gets_the_latest_frame_and_the_rest_are_counted():
    seen = []

    def on_frame(frame):
        seen.append(frame["index"])
        time.sleep(0.2)  # far slower than 30 frames a second

    session = videt.run(seconds=1.0, fps=30, synthetic_size=(160, 120), max_disparity=15, pin_threads=False,
                        realtime_priority=False, on_frame=on_frame)
    assert session.running
    result = session.result()
    metrics = result["metrics"]
    assert metrics["clock"] == "real_time" and metrics["end_reason"] == "time"
    assert result["frames_delivered"] == len(seen) >= 2
    assert result["frames_skipped"] > 0
    assert len(seen) + result["frames_skipped"] == metrics["frames"]  # each frame delivered or replaced
    assert seen == sorted(set(seen))
    assert metrics["frames"] > 10  # the pipeline went on at its own pace
