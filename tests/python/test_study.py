"""slamtune.Study on a stored pipeline study: DataFrames against the storage itself, and the
CLI's answers (recommend, importance) as the same dicts."""

import sqlite3

import numpy as np
import pandas as pd
import pytest

import slamtune
from conftest import cli_json, run_cli


def database(study_file):
    return study_file.parent / "pystudy.db"


def test_open_by_file_and_by_url(stored_study):
    by_file = slamtune.Study.open(stored_study)
    assert by_file.name == "pystudy"
    assert by_file.storage == f"sqlite:{database(stored_study)}"
    by_url = slamtune.Study.open(by_file.storage)
    assert by_url.name == "pystudy"
    # The pipeline recorded its study file: the URL alone finds it.
    assert by_url.study_file == str(stored_study)
    assert slamtune.Study.open(by_file.storage, name="pystudy").name == "pystudy"


def test_open_errors_say_what_to_change(stored_study, tmp_path):
    url = f"sqlite:{database(stored_study)}"
    with pytest.raises(ValueError, match="no study 'other'.*'pystudy'"):
        slamtune.Study.open(url, name="other")
    with pytest.raises(ValueError, match="unknown keyword 'nmae'"):
        slamtune.Study.open(url, nmae="pystudy")
    with pytest.raises(slamtune.InputError, match=str(tmp_path / "missing.db")):
        slamtune.Study.open(f"sqlite:{tmp_path / 'missing.db'}")
    # A study file's own errors name its file and line.
    bad = tmp_path / "bad.yaml"
    bad.write_text("study: x\nstpes: []\n")
    with pytest.raises(slamtune.InputError, match=f"{bad}:[0-9]+:"):
        slamtune.Study.open(bad)


def stored_rows(study_file, query):
    with sqlite3.connect(database(study_file)) as connection:
        return connection.execute(query).fetchall()


def test_trials_dataframe_is_the_stored_trials(stored_study):
    frame = slamtune.Study.open(stored_study).trials_dataframe()
    rows = stored_rows(stored_study,
                       "SELECT number, step, state, objective, key FROM trials ORDER BY number")
    assert len(frame) == len(rows) > 0
    assert list(frame.columns[:4]) == ["number", "step", "state", "value"]
    assert {"params_noise", "params_frames", "key", "optimizer_id", "runs", "run_seconds",
            "datetime_start", "datetime_complete", "mean_ate_train"} <= set(frame.columns)
    assert frame["number"].dtype == np.int64
    assert frame["value"].dtype == np.float64
    assert frame["params_noise"].dtype == np.float64
    assert frame["state"].dtype == object and frame["step"].dtype == object
    assert isinstance(frame["datetime_complete"].dtype, pd.DatetimeTZDtype)
    assert (frame["duration"].dropna() >= pd.Timedelta(0)).all()
    assert frame["number"].tolist() == [r[0] for r in rows]
    assert frame["step"].tolist() == [r[1] for r in rows]
    assert frame["state"].tolist() == [r[2] for r in rows]
    assert frame["key"].tolist() == [r[4] for r in rows]
    stored = np.array([np.nan if r[3] is None else r[3] for r in rows])
    np.testing.assert_array_equal(frame["value"].to_numpy(), stored)
    train = frame[frame["step"] == "rs"]
    assert len(train) > 0 and train["optimizer_id"].notna().all()
    assert (train["params_noise"].between(0.001, 0.25)).all()
    assert frame[frame["step"] == "baseline"]["optimizer_id"].isna().all()


def test_runs_dataframe_is_the_stored_runs(stored_study):
    frame = slamtune.Study.open(stored_study).runs_dataframe()
    rows = stored_rows(stored_study, "SELECT runs.id, trials.number, runs.sequence, runs.seed, "
                                     "runs.state FROM runs JOIN trials ON trials.id = "
                                     "runs.trial_id ORDER BY runs.id")
    assert len(frame) == len(rows) > 0
    assert frame["run"].tolist() == [r[0] for r in rows]
    assert frame["trial"].tolist() == [r[1] for r in rows]
    assert frame["sequence"].tolist() == [r[2] for r in rows]
    # SQLite keeps a 64-bit seed as a signed integer.
    assert frame["seed"].dtype == np.uint64
    assert [int(s) for s in frame["seed"]] == [r[3] % 2**64 for r in rows]
    assert (frame["state"] == "finished").all()
    assert set(frame["outcome"]) <= {"ok", "crashed", "timeout", "no_trajectory", "incomplete",
                                     "invalid_trajectory"}
    ok = frame["outcome"] == "ok"
    assert ok.any() and frame.loc[ok, "ate_rmse"].notna().all()
    assert frame["ate_rmse"].dtype == np.float64


def test_steps(stored_study):
    steps = slamtune.Study.open(stored_study).steps()
    # Pipeline order; select stores no trials, and test only those the race let through.
    names = [s["step"] for s in steps]
    assert names[:3] == ["baseline", "rs", "validate"] and set(names[3:]) <= {"test-full"}
    trials = stored_rows(stored_study, "SELECT step, count(*) FROM trials GROUP BY step")
    assert {s["step"]: s["trials"] for s in steps} == dict(trials)
    assert all(s["queued"] == 0 and s["running"] == 0 for s in steps)


def test_recommendation_and_importance_equal_the_cli(stored_study):
    study = slamtune.Study.open(stored_study)
    assert study.recommendation() == cli_json("recommend", stored_study)
    assert study.importance() == cli_json("importance", stored_study)
    assert study.importance("rs") == cli_json("importance", stored_study, "--step", "rs")
    with pytest.raises(slamtune.InputError, match="no-such-step"):
        study.importance("no-such-step")


def test_a_postgresql_study_reads_the_same(stored_study, postgres_database):
    sqlite_study = slamtune.Study.open(stored_study)
    run_cli("storage", "copy", sqlite_study.storage, postgres_database)
    postgres_study = slamtune.Study.open(postgres_database, name="pystudy")
    assert postgres_study.storage == postgres_database
    pd.testing.assert_frame_equal(postgres_study.trials_dataframe(),
                                  sqlite_study.trials_dataframe())
    runs_pg, runs_sqlite = postgres_study.runs_dataframe(), sqlite_study.runs_dataframe()
    # Run ids are the new storage's own; everything else is copied.
    assert len(runs_pg) == len(runs_sqlite)
    pd.testing.assert_frame_equal(runs_pg.drop(columns="run"), runs_sqlite.drop(columns="run"),
                                  check_dtype=False)
    # The study file recorded by the pipeline: the URL alone answers as the CLI does.
    assert postgres_study.recommendation() == sqlite_study.recommendation()
