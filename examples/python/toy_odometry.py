#!/usr/bin/python3
"""Tuning a pure-Python toy odometry with slamtune's ask/tell, on a synthetic sequence.

    slamtune synth --preset small --frames 60 --out /tmp/toy-seq      # a sequence with ground truth
    /usr/bin/python3 examples/python/toy_odometry.py /tmp/toy-seq /tmp/toy-study
    slamtune report /tmp/toy-study/toy.yaml --out /tmp/toy-report       # like any study

The toy is a stand-in for a SLAM system that lives in this process (a network loaded once,
say): it "measures" each frame-to-frame motion as the ground truth's plus noise and a scale
error, and smooths the measured motions with a gain. Two parameters matter: `scale_bias`
(best at 0) and `smoothing` (best in between: too little keeps the noise, too much lags on
curves). slamtune's TPE finds both; every trial is stored in the study like a run of any
target, so `report`, `export`, `recommend` and `serve` work on it. Run the script again after
killing it (Ctrl-C, kill -9) and it resumes the study: no trial is stored twice.
"""

import pathlib
import sys

import numpy as np

import slamtune


def toy_odometry(ground_truth, config, seed):
    """Estimated poses, one per frame: noisy, biased, smoothed increments of the ground truth."""
    rng = np.random.default_rng(seed)
    steps = np.diff(ground_truth.positions, axis=0)
    measured = steps * (1.0 + config["scale_bias"]) + rng.normal(scale=0.08, size=steps.shape)
    gain = config["smoothing"]
    smoothed = np.empty_like(measured)
    state = measured[0]
    for k, step in enumerate(measured):
        state = gain * state + (1.0 - gain) * step
        smoothed[k] = state
    positions = np.vstack([ground_truth.positions[:1],
                           ground_truth.positions[0] + np.cumsum(smoothed, axis=0)])
    # Orientations as the ground truth's (the toy tracks position only).
    return slamtune.Trajectory(None, positions, ground_truth.orientations)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sequence, folder = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    folder.mkdir(parents=True, exist_ok=True)
    storage, name = f"sqlite:{folder / 'toy.db'}", "toy"
    if (folder / "toy.yaml").exists():
        study = slamtune.Study.open(folder / "toy.yaml")  # resumes where it stopped
    else:
        study = slamtune.Study.create(
            storage, name,
            space={"scale_bias": {"type": "float", "min": -0.2, "max": 0.2, "default": 0.1},
                   "smoothing": {"type": "float", "min": 0.0, "max": 0.95, "default": 0.9}},
            optimizer={"kind": "tpe"}, seed=1, sequences={"toy": sequence}, budget=40)
    ground_truth = slamtune.read_trajectory(sequence / "poses.txt")
    while (trial := study.ask()) is not None:
        frames = slice(trial.first_frame, trial.end_frame)
        truth = slamtune.Trajectory(None, ground_truth.positions[frames],
                                    ground_truth.orientations[frames])
        estimate = toy_odometry(truth, trial.config, trial.seed)
        metrics = study.tell(trial, trajectory=estimate)
        print(f"trial {trial.number:3d} {trial.config} ate {metrics['ate_rmse']:.4f} m")
    trials = study.trials_dataframe()
    best = trials.loc[trials["value"].idxmin()]
    print(f"best of {len(trials)} trials: ate {best['value']:.4f} m with scale_bias "
          f"{best['params_scale_bias']:+.3f}, smoothing {best['params_smoothing']:.2f}")
    study.close()


if __name__ == "__main__":
    main()
