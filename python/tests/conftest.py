"""What the package's tests share: the checkout, the programs beside the
module (the build tree's bin/), and molecube-sim run for real."""
import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = pathlib.Path(os.environ.get("MOLECUBE_BIN_DIR", ROOT / "build" / "bin"))

# A short evaluation with two trials, so that a comparison covers the
# aggregate and the perturbed trial without costing seconds a creature.
SHORT_SIM = """
rest_s: 1
motion_s: 3
max_modules: 10
trials { count: 2 friction_range: 0.05 torque_range: 0.05 aggregate: MIN }
"""


def run_sim(*args):
    """molecube-sim's JSON output for these arguments."""
    out = subprocess.run([str(BIN / "molecube-sim"), *map(str, args), "--json"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


@pytest.fixture
def short_sim_file(tmp_path):
    def make(controller="SINE"):
        path = tmp_path / f"short-{controller}.pbtxt"
        path.write_text(f'controller: "{controller}"\n' + SHORT_SIM)
        return path
    return make
