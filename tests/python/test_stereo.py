"""videt.StereoMatcher: the maps equal `videt stereo`'s byte for byte, the GIL is released and a
matcher is safe from several threads, arrays outlive their matcher, and bad input is refused."""
import gc
import pydoc
import sys
import threading
import time

import numpy as np
import pytest

import videt
from conftest import cli_error, gray_pair, run_cli

# (scene, keywords, the same as `videt stereo` flags)
CASES = [
    ("tsukuba", {}, []),
    ("teddy", {"max_disparity": 59, "window": 7, "median": 0, "uniqueness": False, "threads": 2},
     ["--max-disparity", 59, "--window", 7, "--median", 0, "--no-uniqueness", "--threads", 2]),
    ("cones", {"max_disparity": 59, "fill": False, "lr_tolerance": 2, "texture_variance": 4.0, "simd": "scalar"},
     ["--max-disparity", 59, "--no-fill", "--lr-tolerance", 2, "--texture-variance", 4, "--simd", "scalar"]),
]


@pytest.mark.parametrize("scene,keywords,flags", CASES, ids=[c[0] for c in CASES])
def test_maps_equal_the_commands_byte_for_byte(cli, data_dir, tmp_path, scene, keywords, flags):
    folder = data_dir / "stereo" / scene
    cli_dense, cli_semi = tmp_path / "cli.pfm", tmp_path / "cli_semi.pfm"
    run_cli(cli, "stereo", folder / "left.png", folder / "right.png", "-o", cli_dense, "--semi-dense", cli_semi, *flags)
    left, right = gray_pair(data_dir, scene)
    matcher = videt.StereoMatcher(left.shape[1], left.shape[0], **keywords)
    assert {k: matcher.params[k] for k in keywords if k != "threads"} == {k: v for k, v in keywords.items() if k != "threads"}
    dense = matcher.match(left, right)
    everything = matcher.match_all(left, right)
    py_dense, py_semi = tmp_path / "py.pfm", tmp_path / "py_semi.pfm"
    videt.write_pfm(str(py_dense), dense)
    videt.write_pfm(str(py_semi), everything["semi_dense"])
    assert py_dense.read_bytes() == cli_dense.read_bytes()
    assert py_semi.read_bytes() == cli_semi.read_bytes()
    np.testing.assert_array_equal(dense, videt.read_pfm(str(cli_dense)))
    np.testing.assert_array_equal(everything["disparity"], dense)
    assert everything["rejection"].dtype == np.uint8 and everything["rejection"].shape == dense.shape
    assert set(everything["stage_ms"]) == {"preprocess", "match", "validate", "subpixel", "median", "fill", "smooth"}


def test_an_array_outlives_its_matcher(data_dir):
    left, right = gray_pair(data_dir, "tsukuba")
    matcher = videt.StereoMatcher(left.shape[1], left.shape[0], max_disparity=15)
    first = matcher.match(left, right)
    expected = first.copy()
    second = matcher.match(left, right)  # the matcher's next result goes elsewhere
    del matcher
    gc.collect()
    np.testing.assert_array_equal(first, expected)
    np.testing.assert_array_equal(second, expected)
    assert not first.flags["OWNDATA"] and type(first.base).__name__ == "PyCapsule"


def test_reference_counts(data_dir):
    left, right = gray_pair(data_dir, "tsukuba")
    matcher = videt.StereoMatcher(left.shape[1], left.shape[0], max_disparity=15)
    before = (sys.getrefcount(left), sys.getrefcount(right), sys.getrefcount(matcher))
    for _ in range(3):
        d = matcher.match(left, right)
    assert (sys.getrefcount(left), sys.getrefcount(right), sys.getrefcount(matcher)) == before
    assert sys.getrefcount(d) == 2
    base = d.base
    assert sys.getrefcount(base) == 3  # (d's base, the name, the argument)
    del d
    assert sys.getrefcount(base) == 2


def match_in_threads(matchers, pairs, rounds):
    """Each thread matches its pair `rounds` times on matchers[i % len(matchers)]; the maps back."""
    results = [[] for _ in pairs]
    errors = []

    def work(i):
        try:
            for _ in range(rounds):
                results[i].append(matchers[i % len(matchers)].match(*pairs[i]))
        except Exception as e:  # (re-raised below, in the test's thread)
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(pairs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    return results


def test_one_matcher_from_two_threads_and_two_matchers(data_dir):
    a = gray_pair(data_dir, "tsukuba")
    # The second pair: the same size, other pixels (the views swapped and mirrored: a valid pair).
    b = (np.ascontiguousarray(a[1][:, ::-1]), np.ascontiguousarray(a[0][:, ::-1]))
    size = (a[0].shape[1], a[0].shape[0])
    single = videt.StereoMatcher(*size, max_disparity=15, threads=1)
    expected = [single.match(*a), single.match(*b)]
    assert not np.array_equal(expected[0], expected[1])
    shared = videt.StereoMatcher(*size, max_disparity=15, threads=2)
    for maps, e in zip(match_in_threads([shared], [a, b], 4), expected):
        for m in maps:
            np.testing.assert_array_equal(m, e)
    two = [videt.StereoMatcher(*size, max_disparity=15, threads=1) for _ in range(2)]
    for maps, e in zip(match_in_threads(two, [a, b], 4), expected):
        for m in maps:
            np.testing.assert_array_equal(m, e)


def test_the_gil_is_released_while_matching(data_dir):
    left, right = gray_pair(data_dir, "teddy")
    matcher = videt.StereoMatcher(left.shape[1], left.shape[0], max_disparity=59, threads=1)
    done = threading.Event()
    ticks = [0]

    def count():  # gives the GIL back after every tick: it counts only while no one else holds it
        while not done.is_set():
            ticks[0] += 1
            time.sleep(0)

    old = sys.getswitchinterval()
    sys.setswitchinterval(10.0)  # nothing takes the GIL from a thread that holds it
    counter = threading.Thread(target=count)
    try:
        counter.start()
        while ticks[0] == 0:
            time.sleep(0.001)
        during = 0
        for _ in range(3):
            before = ticks[0]
            matcher.match(left, right)  # the counter ticks meanwhile only if match() let go of the GIL
            during += ticks[0] - before
    finally:
        done.set()
        sys.setswitchinterval(old)
        counter.join()
    assert during > 0


def test_bad_inputs(data_dir):
    left, right = gray_pair(data_dir, "tsukuba")
    matcher = videt.StereoMatcher(left.shape[1], left.shape[0], max_disparity=15)
    with pytest.raises(TypeError, match="left: must have dtype uint8, not float32"):
        matcher.match(left.astype(np.float32), right)
    with pytest.raises(ValueError, match=r"right: shape \(288, 383\) differs from the matcher's \(288, 384\)"):
        matcher.match(left, np.ascontiguousarray(right[:, 1:]))
    with pytest.raises(ValueError, match="right: must be a 2-D array"):
        matcher.match(left, np.dstack([right] * 3))
    with pytest.raises(ValueError, match="left: must be C-contiguous"):
        matcher.match(np.asfortranarray(left), right)


@pytest.mark.parametrize("keywords,flags", [({"window": 8}, ["--window", 8]),
                                            ({"max_disparity": 400}, ["--max-disparity", 400]),
                                            ({"threads": -1}, ["--threads", -1])])
def test_bad_parameters_raise_the_commands_message(cli, data_dir, tmp_path, keywords, flags):
    folder = data_dir / "stereo" / "tsukuba"
    expected = cli_error(cli, "stereo", folder / "left.png", folder / "right.png", "-o", tmp_path / "o.pfm", *flags)
    with pytest.raises(videt.ParameterError) as caught:
        videt.StereoMatcher(384, 288, **keywords)
    assert str(caught.value) == expected
    assert caught.value.keyword == next(iter(keywords))
    assert isinstance(caught.value, ValueError) and isinstance(caught.value, videt.Error)


def test_an_unknown_kernel_set_is_named():
    with pytest.raises(videt.ParameterError, match="^--simd: 'mmx' is not one of scalar, sse2, avx2, avx512, best$"):
        videt.StereoMatcher(384, 288, simd="mmx")


def test_help_reads_well():
    text = pydoc.render_doc(videt.StereoMatcher, renderer=pydoc.plaintext)
    for words in ["max_disparity: int = 63", "window: int = 9", "threads: int = 0", "largest disparity searched, px",
                  "SAD window side, px", "gray levels^2", "px/px", "match(self: videt._videt.StereoMatcher, left", "GIL", "+inf where unknown"]:
        assert words in text, words
    assert videt.StereoMatcher.match.__doc__.startswith("match(self: videt._videt.StereoMatcher, left")
