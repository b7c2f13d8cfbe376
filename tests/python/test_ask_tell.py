"""Ask/tell from Python: trials stored like any other, the same seed giving the same asks, a
killed loop resuming without storing a trial twice, and bad tells refused."""

import os
import sqlite3
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import slamtune
from conftest import ROOT, cli_json, run_cli

SPACE = {"gain": {"type": "float", "min": 0.1, "max": 2.0, "default": 1.5},
         "window": {"type": "int", "min": 1, "max": 9, "default": 3}}


@pytest.fixture(scope="module")
def sequence(tmp_path_factory):
    folder = tmp_path_factory.mktemp("ask_tell_sequence") / "seq"
    run_cli("synth", "--preset", "small", "--frames", 12, "--quiet", "--seed", 7, "--out", folder)
    return folder


@pytest.fixture(scope="module")
def validation(tmp_path_factory):
    """Five held-out sequences (a race on five can show a gain: 2^-5 < 0.05)."""
    root = tmp_path_factory.mktemp("ask_tell_validation")
    for seed in range(5):
        run_cli("synth", "--preset", "small", "--frames", 8, "--quiet", "--seed", 30 + seed,
                "--out", root / f"val-{seed}")
    return sorted(root.iterdir())


def create(folder, name, sequence, seed=1, budget=5, optimizer=None):
    return slamtune.Study.create(f"sqlite:{folder / 'ask.db'}", name, space=SPACE,
                                 optimizer=optimizer or {"kind": "tpe"}, seed=seed,
                                 sequences={"seq": sequence}, budget=budget)


def score(config):
    return (config["gain"] - 0.7) ** 2 + 0.01 * config["window"]


def asks_of(study):
    asked = []
    while (trial := study.ask()) is not None:
        asked.append((trial.number, trial.config, trial.seed))
        study.tell(trial, value=score(trial.config))
    return asked


def test_same_seed_same_asks(tmp_path, sequence):
    first = create(tmp_path, "a", sequence, seed=1, budget=6)
    second = create(tmp_path, "b", sequence, seed=1, budget=6)
    other = create(tmp_path, "c", sequence, seed=2, budget=6)
    a, b, c = asks_of(first), asks_of(second), asks_of(other)
    assert len(a) == 6 and a == b
    assert [config for _, config, _ in a] != [config for _, config, _ in c]
    for study in (first, second, other):
        study.close()


def test_told_values_are_the_trials_values(tmp_path, sequence):
    study = create(tmp_path, "values", sequence, budget=4)
    asked = asks_of(study)
    study.close()
    frame = slamtune.Study.open(study.study_file).trials_dataframe()
    assert frame["number"].tolist() == [number for number, _, _ in asked]
    np.testing.assert_allclose(frame["value"], [score(config) for _, config, _ in asked],
                               rtol=1e-12)
    assert (frame["state"] == "complete").all() and (frame["step"] == "train").all()


def truth_of(trial):
    ground_truth = slamtune.read_trajectory(os.path.join(trial.sequence_path, "poses.txt"))
    frames = slice(trial.first_frame, trial.end_frame)
    return slamtune.Trajectory(None, ground_truth.positions[frames],
                               ground_truth.orientations[frames])


def test_a_told_trajectory_is_scored_like_a_run(tmp_path, sequence):
    study = create(tmp_path, "traj", sequence, budget=2)
    trial = study.ask()
    truth = truth_of(trial)
    rng = np.random.default_rng(trial.seed)
    estimate = slamtune.Trajectory(None, truth.positions * 1.01 +
                                   rng.normal(scale=0.05, size=truth.positions.shape),
                                   truth.orientations)
    metrics = study.tell(trial, trajectory=estimate, sequence="seq")
    expected = slamtune.ape(truth, estimate, align="se3")
    assert metrics["ate_rmse"] == pytest.approx(expected.rmse, rel=1e-12)
    assert metrics["frames_tracked"] == len(truth)
    second = study.ask()
    study.tell(second, failed="diverged at frame 3")
    assert study.ask() is None
    study.close()
    runs = slamtune.Study.open(study.study_file).runs_dataframe()
    assert runs["outcome"].tolist() == ["ok", "crashed"]
    assert runs["ate_rmse"].iloc[0] == pytest.approx(expected.rmse, rel=1e-12)
    assert runs["cause"].iloc[1] == "diverged at frame 3"
    assert runs["seed"].tolist() == [trial.seed, second.seed]


def test_an_asl_sequences_ground_truth_keys_decide_what_a_told_trajectory_pairs_with(tmp_path):
    """The study file's ground_truth: {offset, max_diff} of an ASL sequence reach the scoring of
    a told trajectory (the worker reads them from the study file, as `slamtune worker` does)."""
    asl = tmp_path / "asl"
    run_cli("synth", "--preset", "small", "--layout", "euroc", "--frames", 8, "--quiet",
            "--seed", 7, "--out", asl)
    truth = slamtune.read_trajectory(asl / "mav0" / "state_groundtruth_estimate0" / "data.csv")
    # The truth's poses at the frames' stamps (200 Hz truth, 20 Hz frames, the same first stamp).
    estimate = slamtune.Trajectory(None, truth.positions[::10][:8], truth.orientations[::10][:8])

    def told(name, ground_truth):
        study = slamtune.Study.create(f"sqlite:{tmp_path / 'asl.db'}", name, space=SPACE,
                                      optimizer={"kind": "random"}, seed=1, budget=1,
                                      sequences={"mh": {"path": asl,
                                                        "ground_truth": ground_truth}})
        try:
            return study.tell(study.ask(), trajectory=estimate)
        finally:
            study.close()

    metrics = told("on-time", {"max_diff": 0.001})
    assert metrics["ate_n"] == 8 and metrics["ate_rmse"] < 1e-6
    # The frames moved 2.5 ms (offset) against a truth every 5 ms: none within 1 ms.
    with pytest.raises(slamtune.InputError, match="state_groundtruth_estimate0.*within 0.001 s of its stamp plus 0.0025 s"):
        told("late", {"offset": 0.0025, "max_diff": 0.001})


def test_the_cli_verbs_work_on_an_ask_tell_study(tmp_path, sequence, validation):
    study = slamtune.Study.create(f"sqlite:{tmp_path / 'ask.db'}", "verbs", space=SPACE,
                                  optimizer={"kind": "tpe"}, seed=1, sequences={"seq": sequence},
                                  budget=6, validation=validation)
    steps = {}
    while (trial := study.ask()) is not None:
        steps[trial.step] = steps.get(trial.step, 0) + 1
        # The default's runs set nothing; config still names every parameter.
        assert set(trial.config) == set(SPACE)
        if trial.step == "baseline":
            assert trial.changes == {}
        study.tell(trial, value=score(trial.config) * (1 + 0.01 * (trial.seed % 5)))
    study.close()
    # The default 3 times, 6 trained, then the best against the default: 5 sequences x 3 seeds
    # each.
    assert steps == {"baseline": 3, "train": 6, "validate": 30}
    study_file = study.study_file
    answer = cli_json("recommend", study_file)
    assert answer == slamtune.Study.open(study_file).recommendation()
    assert answer["recommendation"] == "config"
    run_cli("report", study_file, "--out", tmp_path / "report")
    assert (tmp_path / "report" / "index.html").exists()
    run_cli("export", study_file, "--format", "csv", "--out", tmp_path / "export")
    assert any((tmp_path / "export").iterdir())
    assert "train" in run_cli("study", "status", study_file).stdout
    assert_served(study.storage, "verbs")


def assert_served(storage, name):
    """`slamtune serve --storage URL` lists the study on its front page."""
    import socket
    import time
    import urllib.request
    from conftest import BIN
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    server = subprocess.Popen([str(BIN / "slamtune"), "serve", "--storage", storage, "--port",
                               str(port)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        for _ in range(100):
            try:
                page = urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=5).read()
                break
            except OSError:
                time.sleep(0.05)
        else:
            pytest.fail(f"serve did not answer: {server.stderr.read1().decode()}")
        assert name.encode() in page
    finally:
        server.terminate()
        server.wait()


LOOP = textwrap.dedent("""
    import os, signal, sys
    import slamtune
    study = slamtune.Study.create(sys.argv[1], "killed", space={space!r},
                                  optimizer={{"kind": "random"}}, seed=3,
                                  sequences={{"seq": sys.argv[2]}}, budget=6)
    for told in range(3):
        trial = study.ask()
        study.tell(trial, value=trial.config["gain"])
    trial = study.ask()
    print(trial.number, flush=True)
    os.kill(os.getpid(), signal.SIGKILL)  # between ask and tell
""").format(space=SPACE)


def test_a_killed_loop_resumes_storing_no_trial_twice(tmp_path, sequence):
    storage = f"sqlite:{tmp_path / 'ask.db'}"
    killed = subprocess.run([sys.executable, "-c", LOOP, storage, str(sequence)],
                            capture_output=True, text=True,
                            env=dict(os.environ, PYTHONPATH=str(ROOT / "build" / "python")
                                     if "PYTHONPATH" not in os.environ else
                                     os.environ["PYTHONPATH"]))
    assert killed.returncode == -9, killed.stderr
    unfinished = int(killed.stdout.split()[0])
    study = slamtune.Study.open(tmp_path / "killed.yaml")
    trial = study.ask(timeout=60)
    # The run the dead loop held is queued again and asked first.
    assert trial is not None and trial.number == unfinished
    study.tell(trial, value=trial.config["gain"])
    told = 4
    while (trial := study.ask()) is not None:
        study.tell(trial, value=trial.config["gain"])
        told += 1
    study.close()
    assert told == 6
    with sqlite3.connect(tmp_path / "ask.db") as db:
        trials = db.execute("SELECT number, key, state FROM trials").fetchall()
        runs = db.execute("SELECT trial_id, state, attempts FROM runs ORDER BY id").fetchall()
    assert len(trials) == 6 and len({t[1] for t in trials}) == 6
    assert all(t[2] == "complete" for t in trials)
    assert len(runs) == 6 and len({r[0] for r in runs}) == 6
    assert all(r[1] == "finished" for r in runs)
    assert sorted(r[2] for r in runs) == [1, 1, 1, 1, 1, 2]


def test_bad_tells_say_what_to_change(tmp_path, sequence):
    study = create(tmp_path, "bad", sequence, budget=2)
    trial = study.ask()
    with pytest.raises(ValueError, match="exactly one of"):
        study.tell(trial, value=1.0, failed="x")
    with pytest.raises(ValueError, match="exactly one of"):
        study.tell(trial)
    with pytest.raises(ValueError, match="unknown keyword 'score'"):
        study.tell(trial, score=1.0)
    with pytest.raises(ValueError, match="sequence.*'other'.*'seq'"):
        study.tell(trial, value=1.0, sequence="other")
    with pytest.raises(ValueError, match="value.*finite"):
        study.tell(trial, value=float("nan"))
    with pytest.raises(ValueError, match="orientations"):
        truth = truth_of(trial)
        study.tell(trial, trajectory=slamtune.Trajectory(None, truth.positions,
                                                         truth.orientations * 2))
    study.tell(trial, value=1.0)
    with pytest.raises(ValueError, match="not held by this loop"):
        study.tell(trial, value=1.0)
    study.close()
    with pytest.raises(ValueError, match="'gain' has no default"):
        slamtune.Study.create(f"sqlite:{tmp_path / 'x.db'}", "x",
                              space={"gain": {"type": "float", "min": 0, "max": 1}},
                              optimizer={"kind": "tpe"}, sequences={"seq": sequence})
    with pytest.raises(ValueError, match="unknown keyword 'seeds'"):
        slamtune.Study.create(f"sqlite:{tmp_path / 'x.db'}", "x", space=SPACE, seeds=1,
                              optimizer={"kind": "tpe"}, sequences={"seq": sequence})
    with pytest.raises(ValueError, match="exists already"):
        create(tmp_path, "bad", sequence)


def test_the_worked_example_runs(tmp_path, sequence):
    out = subprocess.run([sys.executable, str(ROOT / "examples" / "python" / "toy_odometry.py"),
                          str(sequence), str(tmp_path / "toy")], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "best of 40 trials" in out.stdout
    assert out.stdout.count("trial ") == 40
