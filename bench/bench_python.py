#!/usr/bin/env python3
"""The Python call's overhead on StereoMatcher.match: a 640 x 480 pair (Middlebury's teddy,
resized by nearest-neighbour sampling), disparities 0..63, matched from Python and in a C++ loop
in the same process (StereoMatcher._time_compute: the views copied once, the result's storage
reused, as a C++ program calls the matcher), one after the other so that each pair sees the same
machine; the overhead is the median of the pairs' differences. The overhead is the argument checks, the copy of both views, the GIL released and taken
back, and the result handed over as a new array (its first touch included). Prints the medians and
the overhead in % of the C++ match; also against the matcher's own time inside each Python call
(last_compute_s).

  PYTHONPATH=build/python python3 bench/bench_python.py [--calls 200] [--threads 1] [--scene data/stereo/teddy]
"""
import argparse
import pathlib
import statistics
import time

import numpy as np

import videt


def resized(image, width, height):
    rows = (np.arange(height) * image.shape[0] // height).astype(np.intp)
    columns = (np.arange(width) * image.shape[1] // width).astype(np.intp)
    return np.ascontiguousarray(image[rows][:, columns])


def main():
    here = pathlib.Path(__file__).resolve().parents[1]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=200)
    parser.add_argument("--threads", type=int, default=1, help="matcher threads (0 = all cores)")
    parser.add_argument("--scene", default=str(here / "data" / "stereo" / "teddy"))
    o = parser.parse_args()
    scene = pathlib.Path(o.scene)
    left = resized(videt.read_image(str(scene / "left.png"), gray=True), 640, 480)
    right = resized(videt.read_image(str(scene / "right.png"), gray=True), 640, 480)
    matcher = videt.StereoMatcher(640, 480, max_disparity=63, threads=o.threads)
    for _ in range(3):  # warm: buffers sized, caches filled
        matcher.match(left, right)
    call_s, inside_s, loop_s = [], [], []
    for _ in range(o.calls):  # in pairs: one call from Python, one in C++, on the same machine's moment
        t0 = time.perf_counter()
        matcher.match(left, right)
        call_s.append(time.perf_counter() - t0)
        inside_s.append(matcher.last_compute_s)
        loop_s += matcher._time_compute(left, right, 1)
    loop = statistics.median(loop_s)
    overhead = statistics.median(c - m for c, m in zip(call_s, loop_s))
    inside = statistics.median(c - m for c, m in zip(call_s, inside_s))
    print(f"640x480, disparities 0..63, {matcher.threads} thread(s), {o.calls} pairs of calls (medians): "
          f"match() in a C++ loop {loop * 1e3:.3f} ms, from Python {statistics.median(call_s) * 1e3:.3f} ms; "
          f"overhead {overhead * 1e6:.0f} us = {100 * overhead / loop:.2f}% of the match "
          f"({inside * 1e6:.0f} us = {100 * inside / loop:.2f}% against the matcher's own time inside the call)")

if __name__ == "__main__":
    main()
