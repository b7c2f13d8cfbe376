"""slamtune.ape / rpe / drift give what the CLI prints with --json, to 1e-12, on files, on
Trajectory objects read from them and on Trajectory objects built from numpy arrays."""

import numpy as np
import pytest

import slamtune
from agreement import assert_same
from conftest import cli_json

# (Python keywords, the same as CLI options)
APE_CASES = [
    ({}, []),
    ({"align": "se3"}, ["--align", "se3"]),
    ({"align": "sim3"}, ["--align", "sim3"]),
    ({"align": "scale"}, ["--align", "scale"]),
    ({"align": "origin"}, ["--align", "origin"]),
    ({"align": "sim3", "n_to_align": 200}, ["--align", "sim3", "--n-to-align", "200"]),
    ({"align": "se3", "relation": "angle_deg"}, ["--align", "se3", "--relation", "angle_deg"]),
    ({"align": "sim3", "assoc": "tum"}, ["--align", "sim3", "--assoc", "tum"]),
    ({"align": "sim3", "offset": 0.02, "max_diff": 0.05},
     ["--align", "sim3", "--offset", "0.02", "--max-diff", "0.05"]),
]
RPE_CASES = [
    ({}, []),
    ({"delta": 10, "unit": "meters"}, ["--delta", "10", "--unit", "meters"]),
    ({"delta": 5, "all_pairs": True, "relation": "angle_deg"},
     ["--delta", "5", "--all-pairs", "--relation", "angle_deg"]),
    ({"delta": 20, "unit": "meters", "all_pairs": True, "align": "sim3"},
     ["--delta", "20", "--unit", "meters", "--all-pairs", "--align", "sim3"]),
]


def tum_arrays(path):
    """A TUM file as slamtune.Trajectory(stamps, positions, orientations w x y z) from numpy."""
    rows = np.loadtxt(path)
    return slamtune.Trajectory(rows[:, 0], rows[:, 1:4], rows[:, [7, 4, 5, 6]])


@pytest.mark.parametrize("keywords, options", APE_CASES)
def test_ape_equals_cli(tum_pair, keywords, options):
    gt, est = tum_pair
    expected = cli_json("ape", gt, est, *options)
    assert_same(slamtune.ape(gt, est, **keywords).to_dict(), expected)
    read = slamtune.ape(slamtune.read_trajectory(gt), slamtune.read_trajectory(est), **keywords)
    assert_same(read.to_dict(), expected)
    # From arrays the quaternions are normalised as the reader does: the same figures.
    assert_same(slamtune.ape(tum_arrays(gt), tum_arrays(est), **keywords).to_dict(), expected)


@pytest.mark.parametrize("keywords, options", RPE_CASES)
def test_rpe_equals_cli(tum_pair, keywords, options):
    gt, est = tum_pair
    expected = cli_json("rpe", gt, est, *options)
    assert_same(slamtune.rpe(gt, est, **keywords).to_dict(), expected)
    assert_same(slamtune.rpe(tum_arrays(gt), tum_arrays(est), **keywords).to_dict(), expected)


def test_drift_equals_cli(tum_pair, kitti_pair):
    for gt, est in (tum_pair, kitti_pair):
        expected = cli_json("drift", gt, est)
        result = slamtune.drift(gt, est)
        assert_same(result.to_dict(), expected)
        assert result.segments == expected["segments"] > 0
        assert_same(result.per_length, expected["per_length"])


def test_kitti_files_equal_cli(kitti_pair):
    gt, est = kitti_pair
    for keywords, options in APE_CASES[:7]:
        assert_same(slamtune.ape(gt, est, **keywords).to_dict(), cli_json("ape", gt, est, *options))
    for keywords, options in RPE_CASES:
        assert_same(slamtune.rpe(gt, est, **keywords).to_dict(), cli_json("rpe", gt, est, *options))


def test_result_attributes_are_the_dict(tum_pair):
    gt, est = tum_pair
    result = slamtune.ape(gt, est, align="sim3")
    stats = result.to_dict()["stats"]
    for name in ("rmse", "mean", "median", "std", "min", "max", "sse"):
        assert getattr(result, name) == stats[name]
    assert result.stats == stats
    assert result.scale == result.to_dict()["alignment"]["scale"] != 1.0
    assert result.alignment.shape == (4, 4)
    assert result.errors.shape == (result.n,)
    assert np.sqrt(np.mean(result.errors**2)) == pytest.approx(result.rmse, rel=1e-12)
    assert not result.errors.flags.writeable


def test_aligned_estimate_is_the_alignment_applied(tum_pair):
    gt, est = tum_pair
    result = slamtune.ape(gt, est, align="sim3")
    estimate = slamtune.read_trajectory(est)
    expected = estimate.positions @ result.alignment[:3, :3].T + result.alignment[:3, 3]
    assert len(result.aligned) == len(estimate)
    np.testing.assert_allclose(result.aligned.positions, expected, rtol=0, atol=1e-9)
    # Aligned onto the reference: its APE without alignment is the aligned one.
    again = slamtune.ape(gt, result.aligned)
    assert again.rmse == pytest.approx(result.rmse, rel=1e-9)


def test_rpe_pairs(tum_pair):
    gt, est = tum_pair
    result = slamtune.rpe(gt, est, delta=3)
    assert result.pairs.shape == (result.n, 2)
    assert (result.pairs[:, 1] - result.pairs[:, 0] == 3).all()


# evo 1.36.5's figures (../shared/testdata/evo-kitti00/README.md).
EVO_APE = {
    ("ORB", "none"): (7.790288882656827, 7.01175040166684, 6.801631674560281, 3.3946954473076767,
                      4.000000055511189e-09, 13.45850880738189, 275586.9365744946),
    ("ORB", "se3"): (1.3034497145650565, 1.1569971285390057, 1.065624769555858, 0.6002822693968419,
                     0.06931322021481341, 3.587949120678979, 7715.073440293161),
    ("ORB", "sim3"): (0.9377090736114021, 0.8726926319693074, 0.8446910134862976,
                      0.34308290082666193, 0.17951466688000844, 2.6934998636134546,
                      3992.8936108752523),
    ("SPTAM", "se3"): (3.738487907582613, 3.4909766330848684, 3.6425846417432637,
                       1.3376748418045645, 0.694787347406252, 7.7689774065713175,
                       63466.34122337722),
}


@pytest.mark.parametrize("estimate, align", sorted(EVO_APE))
def test_evo_kitti00_ape(kitti00, estimate, align):
    gt, est = kitti00 / "KITTI_00_gt.txt", kitti00 / f"KITTI_00_{estimate}.txt"
    result = slamtune.ape(gt, est, align=align)
    assert result.n == 4541
    figures = (result.rmse, result.mean, result.median, result.std, result.min, result.max,
               result.sse)
    for name, value, evo in zip(("rmse", "mean", "median", "std", "min", "max", "sse"), figures,
                                EVO_APE[(estimate, align)]):
        assert value == pytest.approx(evo, rel=1e-9), name
    assert_same(result.to_dict(), cli_json("ape", gt, est, "--align", align))
    if align == "sim3":
        assert result.scale == pytest.approx(1.004698076452663, rel=1e-9)


def test_evo_kitti00_other_figures(kitti00):
    gt, orb = kitti00 / "KITTI_00_gt.txt", kitti00 / "KITTI_00_ORB.txt"
    ground_truth = slamtune.read_trajectory(gt)
    estimate = slamtune.read_trajectory(orb)
    rotation = slamtune.ape(ground_truth, estimate, align="se3", relation="angle_deg")
    assert rotation.rmse == pytest.approx(0.756300514, abs=5e-10)
    assert_same(rotation.to_dict(),
                cli_json("ape", gt, orb, "--align", "se3", "--relation", "angle_deg"))
    rpe1 = slamtune.rpe(ground_truth, estimate)
    assert (rpe1.n, rpe1.rmse) == (4540, pytest.approx(0.028120377, abs=5e-10))
    assert_same(rpe1.to_dict(), cli_json("rpe", gt, orb))
    rpe10 = slamtune.rpe(ground_truth, estimate, delta=10, unit="meters")
    assert (rpe10.n, rpe10.rmse) == (353, pytest.approx(0.22626134329310163, rel=1e-9))
    assert_same(rpe10.to_dict(), cli_json("rpe", gt, orb, "--delta", "10", "--unit", "meters"))
    drift = slamtune.drift(ground_truth, estimate)
    assert drift.segments == 3283
    assert drift.t_err_percent == pytest.approx(0.699729, abs=5e-7)
    assert_same(drift.to_dict(), cli_json("drift", gt, orb))
    # With the times file the poses carry stamps and are associated by time.
    timed = slamtune.ape(gt, orb, align="sim3", ref_times=kitti00 / "KITTI_00_gt_times.txt",
                         est_times=kitti00 / "KITTI_00_gt_times.txt")
    assert_same(timed.to_dict(),
                cli_json("ape", gt, orb, "--align", "sim3", "--ref-times",
                         kitti00 / "KITTI_00_gt_times.txt", "--est-times",
                         kitti00 / "KITTI_00_gt_times.txt"))
