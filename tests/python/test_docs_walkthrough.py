"""The notebook-style walk-through of docs/usage/python.md runs as written (on the stored test
study, with its paths and step name put in), so the page and the package agree."""

import os

from conftest import ROOT


def test_walkthrough_runs(stored_study, tmp_path):
    page = (ROOT / "docs" / "usage" / "python.md").read_text()
    code = page.split("## A notebook-style walk-through")[1].split("```python")[1].split("```")[0]
    code = (code.replace("studies/main-job.yaml", str(stored_study))
            .replace("data/test-a/poses.txt", str(stored_study.parent / "test-a" / "poses.txt"))
            .replace('trials["step"] == "train"', 'trials["step"] == "rs"'))
    here = os.getcwd()
    os.chdir(tmp_path)
    try:
        exec(compile(code, "docs/usage/python.md", "exec"), {})
    finally:
        os.chdir(here)
    for figure in ("convergence.png", "importance.png", "trajectories.png"):
        assert (tmp_path / figure).stat().st_size > 1000
