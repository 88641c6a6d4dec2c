"""The examples in python/examples/ are notebooks; each is executed here as
a user would run it (jupyter-nbconvert --execute), and must make its figure."""
import os
import subprocess
import sys

import pytest

from conftest import ROOT

EXAMPLES = ROOT / "python" / "examples"
FIGURES = {
    "evaluate_creature": ["python-walker.png"],
    "analyse_run": ["python-fitness.png", "python-lineage.png"],
    "custom_search": ["python-es.png"],
    "drive_a_creature": ["python-policy.png"],
}


def test_every_notebook_is_tested():
    assert sorted(p.stem for p in EXAMPLES.glob("*.ipynb")) == sorted(FIGURES)


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_a_notebook_runs_and_draws(name, tmp_path):
    env = dict(os.environ, MOLECUBE_ROOT=str(ROOT), MOLECUBE_FIGURES=str(tmp_path),
               MOLECUBE_GENERATIONS="3")
    ran = subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute",
                          "--ExecutePreprocessor.timeout=300", "--output-dir", str(tmp_path),
                          str(EXAMPLES / f"{name}.ipynb")],
                         env=env, cwd=EXAMPLES, capture_output=True, text=True)
    assert ran.returncode == 0, ran.stderr[-3000:]
    for figure in FIGURES[name]:
        png = (tmp_path / figure).read_bytes()
        assert png.startswith(b"\x89PNG") and len(png) > 10000, figure
