#!/usr/bin/python3
"""Speed goals of the Python package (issue 37), measured; prints figures, asserts nothing.

    /usr/bin/python3 bench/python_speed.py [--build build] [--poses 1000000] [--repeats 7]
                                           [--trials 100000] [--only import,ape,dataframe]

- import: `import slamtune` in a fresh interpreter (median of 15 processes), goal <= 150 ms;
  also the first Trajectory, which loads numpy.
- ape: slamtune.ape on a pair of --poses poses given as numpy arrays (Trajectory built from the
  arrays, then ape sim3), against bench/python_ape_reference.cpp calling evaluate_ape on the
  same pair in memory; goal <= 1.2x. Also ape alone on Trajectory objects.
- dataframe: Study.trials_dataframe() of a stored study of --trials trials, goal <= 1 s.
See bench/README.md (figures measured) and docs/usage/python.md.
"""

import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]


def median_seconds(call, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return statistics.median(times), min(times)


def bench_import(python, env):
    code = ("import time; t = time.perf_counter(); import slamtune; a = time.perf_counter(); "
            "slamtune.Trajectory(None, [[0, 0, 0]], [[1, 0, 0, 0]]); b = time.perf_counter(); "
            "print(a - t, b - t)")
    imports, firsts = [], []
    for _ in range(15):
        out = subprocess.run([python, "-c", code], env=env, capture_output=True, text=True,
                             check=True).stdout.split()
        imports.append(float(out[0]))
        firsts.append(float(out[1]))
    print(f"import_slamtune_ms median {1e3 * statistics.median(imports):.1f} "
          f"min {1e3 * min(imports):.1f} (goal <= 150)")
    print(f"import_and_first_trajectory_ms median {1e3 * statistics.median(firsts):.1f} "
          f"(numpy loaded on first use)")


def write_raw(path, stamps, positions, quaternions):
    import numpy as np
    np.concatenate([[float(len(stamps))], stamps, positions.ravel(), quaternions.ravel()]).tofile(path)


def bench_ape(args, folder):
    import numpy as np
    import slamtune
    n = args.poses
    rng = np.random.default_rng(1)
    stamps = np.arange(n) * 0.05
    steps = rng.normal(scale=[0.5, 0.5, 0.05], size=(n, 3))
    positions = np.cumsum(steps, axis=0)
    q = rng.normal(size=(n, 4)) * [1, 0.05, 0.05, 0.05] + [3, 0, 0, 0]
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    est_positions = 1.02 * positions + rng.normal(scale=0.2, size=(n, 3)) + [3, -1, 0.5]
    ref_file, est_file = folder / "ref.bin", folder / "est.bin"
    write_raw(ref_file, stamps, positions, q)
    write_raw(est_file, stamps, est_positions, q)
    for with_stamps in (False, True):
        label = "stamped (association by time)" if with_stamps else "by index"
        s = stamps if with_stamps else None

        def from_arrays():
            ref = slamtune.Trajectory(s, positions, q)
            est = slamtune.Trajectory(s, est_positions, q)
            return slamtune.ape(ref, est, align="sim3")

        python_total, _ = median_seconds(from_arrays, args.repeats)
        ref, est = slamtune.Trajectory(s, positions, q), slamtune.Trajectory(s, est_positions, q)
        python_ape, _ = median_seconds(lambda: slamtune.ape(ref, est, align="sim3"), args.repeats)
        command = [str(args.build / "bin" / "python_ape_reference"), str(ref_file), str(est_file),
                   "--align", "sim3", "--repeats", str(args.repeats)]
        if with_stamps:
            command.append("--stamps")
        out = dict(line.split() for line in subprocess.run(
            command, capture_output=True, text=True, check=True).stdout.splitlines()
                   if not line.startswith("ape_cpp_seconds "))
        cpp = float(out["ape_cpp_median_seconds"])
        same = abs(float(out["rmse"]) - from_arrays().rmse) <= 1e-12 * max(1, from_arrays().rmse)
        print(f"ape_{n}_poses {label}: C++ evaluate_ape {1e3 * cpp:.1f} ms; Python from numpy "
              f"arrays {1e3 * python_total:.1f} ms = {python_total / cpp:.2f}x (goal <= 1.2x); "
              f"Python ape on Trajectory objects {1e3 * python_ape:.1f} ms = "
              f"{python_ape / cpp:.2f}x; same rmse: {same}")


STUDY = """study: bench
seed: 4
workers: 2
storage: sqlite:{folder}/bench.db
target:
  kind: command
  executable: {fake}
  command: ["{{executable}}", --truth, "{{sequence}}/poses.txt", --first, "{{first_frame}}",
            --frames, "10", --output, "{{output}}", --seed, "{{seed}}", --noise, "{{param:noise}}"]
  parameters:
    - {{name: noise, type: float, default: 0.2, min: 0}}
sequences: {{train: train}}
space:
  noise: {{type: float, min: 0.001, max: 0.25, log: true}}
steps:
  - train: {{name: rs, sequences: [train], optimizer: {{kind: random}}, budget: {{runs: 8}}}}
"""

# The training trials cloned to --trials trials, as bench/read_scale.sh does: each clone a
# config and an objective of its own, the attributes (runs summary) of trial rs #0.
CLONE = """
INSERT INTO trials(study_id, number, step, key, config, state, objective, attributes, created_at)
SELECT t.study_id, 100000 + g, t.step, 'clone-' || g, '{{"noise":' || (0.001 + g * 2.4e-7) || '}}',
  t.state, t.objective * (0.5 + 4 * (0.001 + g * 2.4e-7)), json_set(t.attributes,
  '$.optimizer_id', 100000 + g), t.created_at
FROM trials t, (WITH RECURSIVE s(g) AS (SELECT 1 UNION ALL SELECT g + 1 FROM s WHERE g < {n})
                SELECT g FROM s) AS s
WHERE t.id = (SELECT min(id) FROM trials WHERE step = 'rs');
"""


def bench_dataframe(args, folder):
    """A real 8-trial study (fake_slam) whose train step is cloned in SQL to --trials trials."""
    import sqlite3
    import slamtune
    bin_dir = args.build / "bin"
    subprocess.run([str(bin_dir / "slamtune"), "synth", "--preset", "small", "--frames", "10",
                    "--quiet", "--out", str(folder / "train")], check=True)
    (folder / "study.yaml").write_text(STUDY.format(folder=folder, fake=bin_dir / "fake_slam"))
    subprocess.run([str(bin_dir / "slamtune"), "study", "run", str(folder / "study.yaml"),
                    "--quiet", "--work", str(folder / "runs")], check=True,
                   stdout=subprocess.DEVNULL)
    with sqlite3.connect(folder / "bench.db") as db:
        db.executescript(CLONE.format(n=args.trials - 8))
    study = slamtune.Study.open(folder / "study.yaml")
    seconds, fastest = median_seconds(study.trials_dataframe, 5)
    frame = study.trials_dataframe()
    print(f"trials_dataframe_{len(frame)}_trials median {seconds:.3f} s min {fastest:.3f} s "
          f"(goal <= 1 s); {len(frame.columns)} columns")
    seconds, _ = median_seconds(study.runs_dataframe, 3)
    print(f"runs_dataframe_{len(study.runs_dataframe())}_runs median {seconds:.3f} s")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", type=pathlib.Path, default=ROOT / "build")
    parser.add_argument("--poses", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--trials", type=int, default=100_000)
    parser.add_argument("--only", default="import,ape,dataframe")
    args = parser.parse_args()
    if args.poses < 3 or args.repeats < 1 or args.trials < 9:
        parser.error("--poses must be >= 3, --repeats >= 1 and --trials >= 9")
    package = args.build / "python"
    sys.path.insert(0, str(package))
    env = dict(os.environ, PYTHONPATH=str(package))
    only = set(args.only.split(","))
    with tempfile.TemporaryDirectory() as folder:
        if "import" in only:
            bench_import(sys.executable, env)
        if "ape" in only:
            bench_ape(args, pathlib.Path(folder))
        if "dataframe" in only:
            bench_dataframe(args, pathlib.Path(folder))


if __name__ == "__main__":
    main()
