"""Fixtures of the Python package's tests: the CLI beside it, evo's KITTI data, generated pairs.

ctest (tests/python/CMakeLists.txt) sets PYTHONPATH to build/python, SLAMTUNE_BIN to build/bin
and SLAMTUNE_SHARED_DIR to ../shared; run by hand from a checkout the defaults are the same.
"""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = pathlib.Path(os.environ.get("SLAMTUNE_BIN", ROOT / "build" / "bin"))
SHARED = pathlib.Path(os.environ.get("SLAMTUNE_SHARED_DIR", ROOT.parent / "shared"))
KITTI00 = SHARED / "testdata" / "evo-kitti00"


def run_cli(*args, check=True):
    """Runs build/bin/slamtune with `args`; returns the CompletedProcess (text)."""
    program = BIN / "slamtune"
    if not program.exists():
        pytest.fail(f"{program} is missing: build it first (bash scripts/build.sh)")
    return subprocess.run([str(program), *map(str, args)], capture_output=True, text=True,
                          check=check)


def cli_json(*args):
    """The object `slamtune ARGS --json` prints."""
    return json.loads(run_cli(*args, "--json").stdout)


@pytest.fixture(scope="session")
def kitti00():
    """evo's KITTI 00 files (ground truth, ORB-SLAM2, S-PTAM); the test skips without them."""
    if not (KITTI00 / "KITTI_00_gt.txt").exists():
        pytest.skip(f"evo's KITTI 00 test data is not in {KITTI00}")
    return KITTI00


@pytest.fixture(scope="session")
def tum_pair(tmp_path_factory):
    """A stamped ground truth and an estimate of it (scale error, drift, noise), TUM files."""
    folder = tmp_path_factory.mktemp("pair")
    gt, est = folder / "gt.txt", folder / "est.txt"
    run_cli("traj", "generate", gt, est, "--poses", 1500, "--seed", 3)
    return gt, est


@pytest.fixture(scope="session")
def kitti_pair(tmp_path_factory):
    """The same kind of pair as KITTI files (no stamps: poses matched by index)."""
    folder = tmp_path_factory.mktemp("kitti_pair")
    gt, est = folder / "gt.txt", folder / "est.txt"
    run_cli("traj", "generate", gt, est, "--poses", 2500, "--seed", 5, "--to", "kitti")
    return gt, est


STUDY_FILE = """study: pystudy
seed: 4
workers: 2
target:
  kind: command
  executable: {fake}
  command: ["{{executable}}", --truth, "{{sequence}}/poses.txt", --first, "{{first_frame}}",
            --frames, "{{param:frames}}", --output, "{{output}}", --seed, "{{seed}}",
            --noise, "{{param:noise}}"]
  timeout: 20s
  parameters:
    - {{name: noise, type: float, default: 0.2, min: 0}}
    - {{name: frames, type: int, default: 10, min: 1}}
sequences:
  train: train
  test-a: test-a
  val-a: val-a
  val-b: val-b
  val-c: val-c
  val-d: val-d
  val-e: val-e
space:
  noise: {{type: float, min: 0.001, max: 0.25, log: true}}
  frames: {{type: int, min: 6, max: 10}}
steps:
  - baseline: {{sequences: [train, test-a], repeats: 2}}
  - train: {{name: rs, sequences: [train], optimizer: {{kind: random}}, budget: {{runs: 14}},
            parameters: space}}
  - select: {{top: 1, fallback: best}}
  - validate: {{sequences: [val-a, val-b, val-c, val-d, val-e], candidates: 1, repeats: 3}}
  - test: {{name: test-full, sequences: [test-a], repeats: 2}}
"""


@pytest.fixture(scope="session")
def stored_study(tmp_path_factory):
    """A finished pipeline study (baseline, a random-search train step, select, validate, test) of the
    stand-in SLAM program fake_slam on two synthetic sequences, run by `slamtune study run`."""
    fake = BIN / "fake_slam"
    if not fake.exists():
        pytest.fail(f"{fake} is missing: build it first (bash scripts/build.sh)")
    folder = tmp_path_factory.mktemp("study")
    # Five validation sequences: the race's unit is the sequence (2^-5 < 0.05).
    names = ("train", "test-a", "val-a", "val-b", "val-c", "val-d", "val-e")
    for seed, name in enumerate(names, start=21):
        run_cli("synth", "--preset", "small", "--frames", 10, "--quiet", "--seed", seed, "--out",
                folder / name)
    study = folder / "study.yaml"
    study.write_text(STUDY_FILE.format(fake=fake))
    run_cli("study", "run", study, "--work", folder / "runs")
    return study


@pytest.fixture(scope="session")
def postgres_database():
    """A fresh database on the private PostgreSQL server of the tests (scripts/
    postgres-private.sh; ctest's 'postgres' fixture starts it). Fails, never skips, when the
    server cannot start: the C++ storage tests behave the same."""
    import secrets
    folder = os.environ.get("SLAMTUNE_TEST_POSTGRES", str(ROOT / "build" / "test-postgres"))
    up = subprocess.run(["bash", str(ROOT / "scripts" / "postgres-private.sh"), "up", folder],
                        capture_output=True, text=True)
    if up.returncode != 0:
        pytest.fail(f"no PostgreSQL server for the test: {up.stderr or up.stdout}")
    base = up.stdout.strip().splitlines()[-1]
    name = "py" + secrets.token_hex(6)
    subprocess.run(["psql", base, "-qAt", "-c", f"CREATE DATABASE {name}"], check=True,
                   capture_output=True)
    return base[:base.rfind("/") + 1] + name
