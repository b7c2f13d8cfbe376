"""slamtune.Study: a study in storage, read as pandas DataFrames, and the CLI's answers.

The compiled module (slamtune._study) and pandas are imported on first use, so that
`import slamtune` stays quick for trajectory work.
"""

import os

from ._traj import InputError

_DATETIME_COLUMNS = ("datetime_start", "datetime_complete", "datetime_queued")


def _refuse_unknown(function, keywords, known):
    unknown = sorted(set(keywords) - set(known))
    if unknown:
        error = InputError(f"{function}: unknown keyword '{unknown[0]}'; the keywords are "
                           f"{', '.join(sorted(known))}")
        error.source, error.line = function, 0
        raise error


def _frame(columns):
    import pandas as pd
    frame = pd.DataFrame(columns)
    for name in _DATETIME_COLUMNS:
        if name in frame:
            frame[name] = pd.to_datetime(frame[name], unit="s", utc=True)
    if "datetime_start" in frame and "datetime_complete" in frame:
        # As Optuna's: the time from the first start to the last end of the trial's runs.
        frame["duration"] = frame["datetime_complete"] - frame["datetime_start"]
    return frame


class Study:
    """A study in SQLite or PostgreSQL storage (see docs/usage/python.md)."""

    def __init__(self, handle):
        self._handle = handle

    @classmethod
    def open(cls, target, **keywords):
        """Opens a stored study: `target` is a study file (YAML) or a storage URL
        ("sqlite:PATH", "postgresql://USER@HOST:PORT/DB").

        Keywords: name (which study of the storage; needed when it holds several), storage
        (a study file's storage, as the CLI's --storage).
        """
        _refuse_unknown("Study.open", keywords, ("name", "storage"))
        from . import _study
        return cls(_study.StudyHandle.open(os.fspath(target), keywords.get("name"),
                                           keywords.get("storage")))

    @property
    def name(self):
        return self._handle.name

    @property
    def storage(self):
        """The storage URL."""
        return self._handle.storage

    @property
    def study_file(self):
        """The study file's path, or None (a study made by ask/tell has none)."""
        return self._handle.study_file

    @property
    def attributes(self):
        return self._handle.attributes

    def trials_dataframe(self):
        """One row per trial, ordered by number, like Optuna's trials_dataframe():
        number, step, state, value (the trial's objective, NaN when it has none), one
        params_<name> column per parameter, key, and for training trials what the optimiser
        asked (optimizer_id, frames_fraction, repeats, group, stage, confirms) and what their
        runs came to (runs, run_seconds, datetime_start, datetime_complete, duration, failure,
        mean_ate_<sequence>)."""
        return _frame(self._handle.trials_columns())

    def runs_dataframe(self):
        """One row per run, ordered by id: run, trial (its number), step, sequence,
        first_frame, end_frame, seed, fidelity, repeat, state, attempts, datetime_queued,
        datetime_start, datetime_complete, duration and, once finished, outcome, cause, ate_rmse,
        wall_seconds, cpu_seconds, peak_rss_kb, exit_code, signal, trajectory and a
        metrics_<key> column per other metric."""
        return _frame(self._handle.runs_columns())

    def steps(self):
        """The study's steps in pipeline order: a dict each (step, trials, queued, running,
        finished, failed, best_value, first_started_at, last_finished_at)."""
        return self._handle.steps()

    def recommendation(self):
        """The dict `slamtune recommend STUDY.yaml --json` prints."""
        return self._handle.recommendation()

    def importance(self, step=""):
        """The dict `slamtune importance STUDY.yaml [--step STEP] --json` prints."""
        return self._handle.importance(step)

    def __repr__(self):
        return f"<slamtune.Study '{self.name}' in {self.storage}>"


# --- ask/tell: the user's own loop as the study's worker (docs/usage/python.md)

def _slamtune_full():
    """The slamtune-full program that drives an ask/tell study (SLAMTUNE_BIN overrides)."""
    import pathlib
    from . import _paths
    folder = pathlib.Path(os.environ.get("SLAMTUNE_BIN", _paths.BIN_DIR))
    program = folder / "slamtune-full"
    if not program.exists():
        raise InputError(f"SLAMTUNE_BIN: {program} is missing; build it (bash scripts/build.sh "
                         "slamtune-full) or set SLAMTUNE_BIN to the folder that holds it")
    return program


def _die_with_parent():
    """In the driver's child process: SIGTERM when the Python process that started it dies, so
    that a killed loop leaves no driver behind (the next one resumes the study)."""
    import ctypes
    import signal
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


def _target_parameters(space):
    """The listing of the ask/tell target: each parameter of the space with its default."""
    parameters = []
    for name, entry in space.items():
        if not isinstance(entry, dict) or "default" not in entry:
            raise InputError(f"space: '{name}' has no default; give the value your system uses "
                             f"untuned, e.g. {{'type': 'float', 'min': 0.1, 'max': 2.0, "
                             f"'default': 1.0}}")
        kind = entry.get("type")
        if kind is None:
            raise InputError(f"space: '{name}' has no type; give int, float, bool or categorical")
        listing = {"name": name, "type": kind, "default": entry["default"]}
        if kind == "categorical" and "values" in entry:
            listing["choices"] = list(entry["values"])
        parameters.append(listing)
    return parameters


class Trial:
    """A trial asked by Study.ask(): run `config` with `seed` on `sequence` (its folder is
    `sequence_path`, frames [first_frame, end_frame)), then Study.tell() what came out.
    `config` holds every parameter of the space (the trial's values over the defaults);
    `changes` only what the trial sets (the default's runs, of a baseline or validate step,
    set nothing)."""

    def __init__(self, row, defaults):
        self._row = row
        self._defaults = defaults

    config = property(lambda self: {**self._defaults, **self._row["config"]})
    changes = property(lambda self: dict(self._row["config"]))
    seed = property(lambda self: self._row["seed"])
    number = property(lambda self: self._row["number"], doc="the trial's number in the study")
    sequence = property(lambda self: self._row["sequence"])
    sequence_path = property(lambda self: self._row["sequence_path"])
    first_frame = property(lambda self: self._row["first_frame"])
    end_frame = property(lambda self: self._row["end_frame"])
    step = property(lambda self: self._row["step"])
    run = property(lambda self: self._row["run"], doc="the id of the run this ask stands for")

    def __repr__(self):
        return (f"<slamtune.Trial {self.number} {self.config} seed={self.seed} "
                f"on {self.sequence}>")


def _sequence_entry(value):
    """A study file's sequence entry: a folder, or a dict with `path` and the entry's other
    keys (frames; an ASL sequence's ground_truth: {offset, max_diff}, docs/usage/sequences.md),
    its path resolved."""
    import pathlib
    if isinstance(value, dict):
        if "path" not in value:
            raise InputError("sequences: an entry given as a dict needs 'path' (the folder)")
        return {**value, "path": str(pathlib.Path(value["path"]).resolve())}
    return str(pathlib.Path(value).resolve())


def _create(cls, storage, name, **keywords):
    import json
    import pathlib
    import sys
    _refuse_unknown("Study.create", keywords,
                    ("space", "optimizer", "seed", "sequences", "budget", "align", "repeats",
                     "study_file", "validation"))
    for required in ("space", "optimizer", "sequences"):
        if required not in keywords:
            raise InputError(f"Study.create: give {required}= (see docs/usage/python.md)")
    space, sequences = keywords["space"], keywords["sequences"]
    if not isinstance(space, dict) or not space:
        raise InputError("space: give a dict of parameters, e.g. {'gain': {'type': 'float', "
                         "'min': 0.1, 'max': 2.0, 'default': 1.0}}")
    if isinstance(sequences, (str, os.PathLike)):
        sequences = {pathlib.Path(sequences).name: sequences}
    if not isinstance(sequences, dict) or not sequences:
        raise InputError("sequences: give a sequence folder or a dict {name: folder}")
    validation = keywords.get("validation") or {}
    if isinstance(validation, (list, tuple)):
        validation = {pathlib.Path(path).name: path for path in validation}
    if not isinstance(validation, dict):
        raise InputError("validation: give a dict {name: folder} of sequences the tuning never "
                         "sees, or a list of folders")
    overlap = sorted(set(validation) & set(sequences))
    if overlap:
        raise InputError(f"validation: '{overlap[0]}' is a training sequence too; validate on "
                         "sequences the tuning never sees")
    if keywords.get("study_file") is not None:
        study_file = pathlib.Path(keywords["study_file"])
    elif storage.startswith("sqlite:") and storage != "sqlite::memory:":
        study_file = pathlib.Path(storage[len("sqlite:"):]).resolve().parent / f"{name}.yaml"
    else:
        raise InputError("study_file: give where to write the study file (a PostgreSQL storage "
                         "has no folder beside it)")
    if study_file.exists():
        raise InputError(f"{study_file}: exists already; continue that study with "
                         f"slamtune.Study.open({str(study_file)!r}) or choose another name")
    train = {"name": "train", "sequences": list(sequences), "optimizer": keywords["optimizer"],
             "parameters": "space", "repeats": keywords.get("repeats", 1)}
    if keywords.get("budget") is not None:
        budget = keywords["budget"]
        train["budget"] = {"runs": budget} if isinstance(budget, int) else budget
    document = {
        "study": name,
        "storage": storage,
        "seed": keywords.get("seed", 1),
        "workers": 1,
        # The runs are done by the Python loop (ask/tell); `slamtune study run` with the local
        # executor would start this command, which says so.
        "target": {"kind": "command", "executable": sys.executable,
                   "command": [sys.executable, "-c",
                               "raise SystemExit('this study is run by a Python ask/tell "
                               "loop: slamtune.Study.open(...).ask()')"],
                   "parameters": _target_parameters(space)},
        "sequences": {key: _sequence_entry(value)
                      for key, value in {**sequences, **validation}.items()},
        "space": space,
        "objective": {"metric": "ate_rmse", "align": keywords.get("align", "se3")},
        "steps": [{"train": train}],
    }
    if validation:
        # The best config races the default on the held-out sequences (method.md): what
        # `slamtune recommend` needs to recommend one. One candidate and one look of 3 seeds
        # a sequence, so that 5 sequences can already show a gain (2^-5 < 0.05). Selection
        # compares with the default's interval on the training sequences: a small baseline
        # step (3 runs of the default each) comes first. The race does not require eq. 4.1,
        # so the best trained config always races.
        document["steps"].insert(0, {"baseline": {"sequences": list(sequences), "repeats": 3}})
        document["steps"] += [{"select": {"top": 1, "fallback": "best"}},
                              {"validate": {"sequences": list(validation), "candidates": 1,
                                            "repeats": 3, "require_eq_4_1": False}}]
    study_file.parent.mkdir(parents=True, exist_ok=True)
    # JSON is YAML: the study file as slamtune reads any other (and checks it now).
    study_file.write_text("# Written by slamtune.Study.create (Python ask/tell).\n" +
                          json.dumps(document, indent=2) + "\n")
    try:
        handle, driver = _study_handle_of_new(study_file)
    except Exception:
        study_file.unlink()
        raise
    study = cls(handle)
    study._driver = driver
    return study


def _study_handle_of_new(study_file):
    """Starts the driver of a new study file and opens the study once the driver made it."""
    import time
    from . import _study
    driver = _start_driver(study_file)
    deadline = time.monotonic() + 60
    while True:
        try:
            return _study.StudyHandle.open(str(study_file), None, None), driver
        except InputError as error:
            if driver.poll() is not None:
                raise InputError(f"{study_file}: the study's driver stopped (exit "
                                 f"{driver.returncode}): {_driver_log_tail(study_file)}") from error
            if time.monotonic() > deadline:
                raise
            time.sleep(0.02)


def _driver_log(study_file):
    return study_file.with_suffix(".driver.log")


def _driver_log_tail(study_file):
    try:
        lines = _driver_log(study_file).read_text().splitlines()
    except OSError:
        return "(no log)"
    return " | ".join(lines[-5:])


def _start_driver(study_file):
    """`slamtune-full study run FILE --executor workers --resume`: asks and tells the optimiser,
    queues the runs this process then claims (ask) and finishes (tell)."""
    import subprocess
    log = open(_driver_log(study_file), "ab")
    try:
        return subprocess.Popen(
            [str(_slamtune_full()), "study", "run", str(study_file), "--executor", "workers",
             "--workers", "1", "--resume", "--quiet"],
            stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
            preexec_fn=_die_with_parent)
    finally:
        log.close()


def _defaults_of(study_file):
    """The parameters' defaults, from the target listing Study.create wrote (JSON); {} for a
    study file written otherwise (its trials' configs are then what they set)."""
    import json
    text = study_file.read_text()
    try:
        document = json.loads(text[text.index("{"):])
        return {p["name"]: p["default"] for p in document["target"]["parameters"]}
    except (ValueError, KeyError, TypeError):
        return {}


def _ask(self, timeout=None):
    """The next trial to run, or None when the study's budget is spent (or timeout seconds
    passed without one). Starts (or restarts, resuming) the study's driver as needed."""
    import pathlib
    import time
    if self.study_file is None:
        raise InputError(f"{self.name}: has no study file, so no driver to ask; open it from "
                         "its study file")
    study_file = pathlib.Path(self.study_file)
    driver = getattr(self, "_driver", None)
    if driver is None:
        driver = self._driver = _start_driver(study_file)
    if getattr(self, "_worker", None) is None:
        from . import _study
        self._worker = _study.AskTellWorker(self.storage, self.name, self._handle.alignment)
    if getattr(self, "_defaults", None) is None:
        self._defaults = _defaults_of(study_file)
    start, pause = time.monotonic(), 0.001
    while True:
        row = self._worker.claim()
        if row is not None:
            return Trial(row, self._defaults)
        if driver.poll() is not None:
            if driver.returncode == 0:
                return None
            raise RuntimeError(f"{study_file}: the study's driver stopped (exit "
                               f"{driver.returncode}): {_driver_log_tail(study_file)}")
        if timeout is not None and time.monotonic() - start > timeout:
            return None
        time.sleep(pause)
        pause = min(2 * pause, 0.05)


def _tell(self, trial, **keywords):
    """Stores what the trial's run came to, in one of three ways:
    tell(trial, trajectory=T) scores T (a slamtune.Trajectory or a file) against the
    sequence's ground truth with the study's objective; tell(trial, value=x) stores x as the
    run's score; tell(trial, failed="why") records a failure. Returns the metrics stored."""
    from ._traj import Trajectory, read_trajectory
    _refuse_unknown("Study.tell", keywords, ("trajectory", "value", "failed", "sequence"))
    given = [k for k in ("trajectory", "value", "failed") if keywords.get(k) is not None]
    if len(given) != 1:
        raise InputError("Study.tell: give exactly one of trajectory=, value= or failed= "
                         f"(got {', '.join(given) or 'none'})")
    if not isinstance(trial, Trial):
        raise InputError(f"Study.tell: trial is a {type(trial).__name__}; give what ask() "
                         "returned")
    worker = getattr(self, "_worker", None)
    if worker is None:
        raise InputError("Study.tell: this Study asked no trial; tell the Study that asked it")
    sequence = keywords.get("sequence")
    if sequence is not None and os.fspath(sequence) not in (trial.sequence, trial.sequence_path):
        raise InputError(f"sequence: is {os.fspath(sequence)!r}, but trial {trial.number} runs "
                         f"on {trial.sequence!r} ({trial.sequence_path}); leave it out or give "
                         "that one")
    if given[0] == "failed":
        if not isinstance(keywords["failed"], str):
            raise InputError("failed: give the cause as a str")
        return worker.tell_failure(trial.run, keywords["failed"])
    if given[0] == "value":
        value = keywords["value"]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"value: is {value!r}; give a number")
        return worker.tell_value(trial.run, float(value))
    trajectory = keywords["trajectory"]
    if not isinstance(trajectory, Trajectory):
        trajectory = read_trajectory(trajectory)
    return worker.tell_trajectory(trial.run, trajectory.stamps, trajectory.positions,
                                  trajectory.orientations)


def _close(self):
    """Stops this loop's worker (its unfinished runs go back to the queue) and the driver."""
    worker = getattr(self, "_worker", None)
    if worker is not None:
        worker.close()
        self._worker = None
    driver = getattr(self, "_driver", None)
    if driver is not None and driver.poll() is None:
        driver.terminate()
        driver.wait()


_create.__doc__ = """Creates a study for ask/tell from this process: Study.create(storage,
name, space={...}, optimizer={"kind": "tpe"}, seed=1, sequences={name: folder or {path: folder,
...}}, budget=runs,
align="se3", repeats=1, validation={name: folder}, study_file=PATH). With validation
sequences, the best configs then race the default on them (select and validate steps, whose
runs ask() hands out too), and `slamtune recommend` answers. Writes its study file (beside a SQLite storage by
default), so that report, export, recommend and serve work on it as on any study."""
Study.create = classmethod(_create)
Study.ask = _ask
Study.tell = _tell
Study.close = _close
