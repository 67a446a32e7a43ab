#!/usr/bin/env python3
"""The Python call's overhead on StereoMatcher.match: a 640 x 480 pair (Middlebury's teddy,
resized by nearest-neighbour sampling), each call timed from Python and against the C++ matcher's
own time for the same pair in the same process (StereoMatcher.last_compute_s). The overhead is the
checks, the copy of both views into the matcher, the GIL released and taken back, and the result
handed over as an array. Prints the medians and the overhead in % of the match.

  PYTHONPATH=build/python python3 bench/bench_python.py [--calls 60] [--threads 1] [--scene data/stereo/teddy]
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
    parser.add_argument("--calls", type=int, default=60)
    parser.add_argument("--threads", type=int, default=1, help="matcher threads (0 = all cores)")
    parser.add_argument("--scene", default=str(here / "data" / "stereo" / "teddy"))
    o = parser.parse_args()
    scene = pathlib.Path(o.scene)
    left = resized(videt.read_image(str(scene / "left.png"), gray=True), 640, 480)
    right = resized(videt.read_image(str(scene / "right.png"), gray=True), 640, 480)
    matcher = videt.StereoMatcher(640, 480, max_disparity=63, threads=o.threads)
    for _ in range(3):  # warm: buffers sized, caches filled
        matcher.match(left, right)
    call_s, compute_s = [], []
    for _ in range(o.calls):
        t0 = time.perf_counter()
        matcher.match(left, right)
        call_s.append(time.perf_counter() - t0)
        compute_s.append(matcher.last_compute_s)
    overhead_s = [c - m for c, m in zip(call_s, compute_s)]
    call, compute, overhead = (statistics.median(v) for v in (call_s, compute_s, overhead_s))
    print(f"640x480, disparities 0..63, {matcher.threads} thread(s), {o.calls} calls: match() {call * 1e3:.2f} ms, "
          f"C++ compute {compute * 1e3:.2f} ms, overhead {overhead * 1e6:.0f} us = {100 * overhead / compute:.2f}% "
          f"of the match (medians)")


if __name__ == "__main__":
    main()
