"""slamtune.Trajectory and read_trajectory: the arrays, their views, and bad input."""

import gc
import threading
import time

import numpy as np
import pytest

import slamtune


def unit_quaternions(n, seed=0):
    q = np.random.default_rng(seed).normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def test_read_trajectory_arrays_are_the_file(tum_pair):
    gt, _ = tum_pair
    rows = np.loadtxt(gt)
    trajectory = slamtune.read_trajectory(gt)
    assert len(trajectory) == len(rows)
    np.testing.assert_array_equal(trajectory.stamps, rows[:, 0])
    np.testing.assert_array_equal(trajectory.positions, rows[:, 1:4])
    # TUM writes qx qy qz qw; the array is w x y z.
    q = rows[:, [7, 4, 5, 6]]
    np.testing.assert_allclose(trajectory.orientations, q / np.linalg.norm(q, axis=1)[:, None],
                               rtol=0, atol=1e-15)


def test_kitti_file_has_no_stamps_unless_a_times_file(kitti_pair, tmp_path):
    gt, _ = kitti_pair
    trajectory = slamtune.read_trajectory(gt)
    assert trajectory.stamps is None
    times = tmp_path / "times.txt"
    np.savetxt(times, np.arange(len(trajectory)) * 0.1)
    timed = slamtune.read_trajectory(gt, times=times)
    np.testing.assert_allclose(timed.stamps, np.arange(len(trajectory)) * 0.1)


def test_views_share_the_trajectory_memory(tum_pair):
    trajectory = slamtune.read_trajectory(tum_pair[0])
    a, b = trajectory.positions, trajectory.positions
    assert np.shares_memory(a, b) and np.shares_memory(trajectory.stamps, trajectory.stamps)
    assert not a.flags.writeable and not trajectory.stamps.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 1.0
    # The orientations are reordered (w first), hence a copy.
    assert not np.shares_memory(trajectory.orientations, trajectory.orientations)


def test_a_view_keeps_its_trajectory_alive():
    positions = np.random.default_rng(1).normal(size=(1000, 3))
    trajectory = slamtune.Trajectory(None, positions, unit_quaternions(1000))
    view = trajectory.positions
    del trajectory
    gc.collect()
    np.testing.assert_array_equal(view, positions)


def test_trajectory_from_arrays_round_trips():
    n = 500
    rng = np.random.default_rng(2)
    stamps = np.cumsum(rng.uniform(0.01, 0.1, n))
    positions = rng.normal(size=(n, 3))
    orientations = unit_quaternions(n, 3)
    trajectory = slamtune.Trajectory(stamps, positions, orientations)
    np.testing.assert_array_equal(trajectory.stamps, stamps)
    np.testing.assert_array_equal(trajectory.positions, positions)
    np.testing.assert_allclose(trajectory.orientations, orientations, rtol=0, atol=1e-15)
    # Any array-like of numbers: lists, float32, Fortran order.
    again = slamtune.Trajectory(list(stamps), np.asfortranarray(positions).astype(np.float32),
                                orientations.tolist())
    np.testing.assert_allclose(again.positions, positions, rtol=1e-6)
    assert slamtune.Trajectory(None, positions, orientations).stamps is None
    assert trajectory.path_length() == pytest.approx(
        np.linalg.norm(np.diff(positions, axis=0), axis=1).sum(), rel=1e-12)


def expect_error(call, *words):
    """`call` raises slamtune.InputError, a ValueError, whose message has every one of `words`."""
    with pytest.raises(ValueError) as caught:
        call()
    assert isinstance(caught.value, slamtune.InputError)
    for word in words:
        assert word in str(caught.value), f"{word!r} not in {str(caught.value)!r}"
    return caught.value


def test_bad_arrays_say_what_to_change():
    n = 10
    p, q = np.zeros((n, 3)), unit_quaternions(n)
    expect_error(lambda: slamtune.Trajectory(None, np.zeros((n, 2)), q),
                 "positions", "(10, 2)", "N x 3")
    expect_error(lambda: slamtune.Trajectory(None, np.zeros(n), q), "positions", "(10,)")
    expect_error(lambda: slamtune.Trajectory(None, p, q[:, :3]), "orientations", "N x 4", "w x y z")
    expect_error(lambda: slamtune.Trajectory(None, p, q[:-1]), "orientations", "9 rows", "10")
    expect_error(lambda: slamtune.Trajectory(np.arange(n - 1.0), p, q), "stamps", "(9,)")
    expect_error(lambda: slamtune.Trajectory(None, np.zeros((0, 3)), np.zeros((0, 4))),
                 "positions", "at least one pose")
    bad = p.copy()
    bad[4, 1] = np.nan
    expect_error(lambda: slamtune.Trajectory(None, bad, q), "positions", "row 4", "finite")
    bad = p.copy()
    bad[2, 0] = np.inf
    expect_error(lambda: slamtune.Trajectory(None, bad, q), "row 2")
    not_unit = q.copy()
    not_unit[7] *= 2
    expect_error(lambda: slamtune.Trajectory(None, p, not_unit), "orientations", "row 7", "norm 2",
                 "unit quaternions")
    nan_q = q.copy()
    nan_q[3, 0] = np.nan
    expect_error(lambda: slamtune.Trajectory(None, p, nan_q), "orientations", "row 3")
    stamps = np.arange(n, dtype=float)
    stamps[5] = 1.0
    expect_error(lambda: slamtune.Trajectory(stamps, p, q), "stamps", "row 5", "backwards")
    stamps = np.arange(n, dtype=float)
    stamps[0] = np.nan
    expect_error(lambda: slamtune.Trajectory(stamps, p, q), "stamps", "row 0", "finite")
    expect_error(lambda: slamtune.Trajectory(None, [["a", "b", "c"]], q[:1]), "positions",
                 "numbers")
    expect_error(lambda: slamtune.Trajectory(None, p, q, frame="world"), "unknown keyword 'frame'",
                 "orientations, positions, stamps")


def test_bad_keywords_say_what_to_change(tum_pair):
    gt, est = tum_pair
    ref = slamtune.read_trajectory(gt)
    expect_error(lambda: slamtune.ape(gt, est, alignment="sim3"), "ape", "unknown keyword",
                 "'alignment'", "align, assoc")
    expect_error(lambda: slamtune.rpe(gt, est, detla=3), "rpe", "unknown keyword 'detla'", "delta")
    expect_error(lambda: slamtune.drift(gt, est, align="se3"), "drift", "unknown keyword 'align'")
    expect_error(lambda: slamtune.read_trajectory(gt, fmt="tum"), "unknown keyword 'fmt'")
    expect_error(lambda: slamtune.ape(gt, est, align="sim4"), "align", "sim4", "sim3")
    expect_error(lambda: slamtune.ape(gt, est, align=3), "align", "give a str")
    expect_error(lambda: slamtune.ape(gt, est, n_to_align=0), "n_to_align", "1 or more")
    expect_error(lambda: slamtune.ape(gt, est, n_to_align=2.5), "n_to_align", "whole number")
    expect_error(lambda: slamtune.ape(gt, est, max_diff=-1), "max_diff", "0 or more")
    expect_error(lambda: slamtune.ape(gt, est, offset="1"), "offset", "number")
    expect_error(lambda: slamtune.ape(gt, est, relation="angle"), "relation", "angle_deg")
    expect_error(lambda: slamtune.rpe(gt, est, unit="miles"), "unit", "meters")
    expect_error(lambda: slamtune.rpe(gt, est, all_pairs=1), "all_pairs", "True or False")
    expect_error(lambda: slamtune.ape(ref, est, ref_times=gt), "ref_times", "applies to a file")
    expect_error(lambda: slamtune.ape(ref, ref, drop_duplicate_stamps=True),
                 "drop_duplicate_stamps")
    expect_error(lambda: slamtune.ape(42, est), "ref", "int", "file path")
    expect_error(lambda: slamtune.read_trajectory(gt, format="g2o"), "format", "g2o")


def test_file_errors_carry_file_and_line(tmp_path, tum_pair):
    bad = tmp_path / "bad.txt"
    lines = open(tum_pair[0]).read().splitlines()[:5]
    lines[3] = "1.3 0 0 zero 0 0 0 1"
    bad.write_text("\n".join(lines) + "\n")
    error = expect_error(lambda: slamtune.read_trajectory(bad), f"{bad}:4:")
    assert (error.source, error.line) == (str(bad), 4)
    # The same from a metric given the file.
    expect_error(lambda: slamtune.ape(tum_pair[0], bad), f"{bad}:4:")
    missing = tmp_path / "missing.txt"
    expect_error(lambda: slamtune.read_trajectory(missing), str(missing))


def test_duplicate_stamps_warn(tmp_path, tum_pair):
    lines = open(tum_pair[0]).read().splitlines()[:20]
    lines.insert(5, lines[4])
    file = tmp_path / "dup.txt"
    file.write_text("\n".join(lines) + "\n")
    with pytest.warns(UserWarning, match="duplicate"):
        assert len(slamtune.read_trajectory(file)) == 21
    with pytest.warns(UserWarning, match="dropped"):
        assert len(slamtune.read_trajectory(file, drop_duplicate_stamps=True)) == 20


def _largest_pause_of_other_thread(call):
    """Runs `call` in a thread; returns (its duration, the longest the main thread was blocked)."""
    window = {}

    def worker():
        window["start"] = time.perf_counter()
        call()
        window["end"] = time.perf_counter()

    thread = threading.Thread(target=worker)
    ticks = []
    thread.start()
    while thread.is_alive():
        ticks.append(time.perf_counter())
    thread.join()
    inside = [t for t in ticks if window["start"] <= t <= window["end"]]
    edges = [window["start"], *inside, window["end"]]
    return window["end"] - window["start"], max(b - a for a, b in zip(edges, edges[1:]))


def test_long_calls_release_the_gil():
    n = 1_000_000
    rng = np.random.default_rng(4)
    positions = np.cumsum(rng.normal(size=(n, 3)), axis=0)
    reference = slamtune.Trajectory(None, positions, unit_quaternions(n, 5))
    estimate = slamtune.Trajectory(None, positions + rng.normal(scale=0.1, size=(n, 3)),
                                   unit_quaternions(n, 6))

    def evaluate():
        slamtune.ape(reference, estimate, align="sim3")
        slamtune.rpe(reference, estimate, delta=5, all_pairs=True)

    duration, pause = _largest_pause_of_other_thread(evaluate)
    # Holding the GIL would block the main thread for a whole evaluation (about half of
    # `duration`); released, it only waits for the scheduler.
    assert pause < duration / 4, f"main thread blocked {pause:.3f} s of {duration:.3f} s"
