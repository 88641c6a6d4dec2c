"""Runs as data, and runs started from Python: run_experiment starts the
real master and workers, and Run reads what they stored."""
import copy
import json
import os
import signal
import sqlite3
import struct
import subprocess
import sys
import textwrap
import time

import pandas
import pytest

import molecube
from conftest import BIN, ROOT

TINY = {
    "name": "tiny", "seed": 3, "population_size": 12, "kept_fraction": 0.25,
    "min_modules": 3, "max_modules": 6, "stop": {"generations": 3},
    "sim": {"rest_s": 1, "motion_s": 2, "max_modules": 6,
            "trials": {"count": 2, "friction_range": 0.05}},
}


def bits(x):
    return struct.pack("<d", x)


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    run_dir = tmp_path_factory.mktemp("runs") / "tiny"
    with open(os.devnull, "w") as quiet:
        run = molecube.run_experiment(molecube.ExperimentConfig.from_dict(TINY), run_dir,
                                      workers=2, log=quiet)
    yield run
    run.close()


def rows(run, sql):
    db = sqlite3.connect(run.dir / "run.db")
    db.row_factory = sqlite3.Row
    try:
        return [dict(r) for r in db.execute(sql)]
    finally:
        db.close()


def test_the_frames_are_run_dbs_rows(tiny_run):
    generations = tiny_run.generations()
    stored = rows(tiny_run, "SELECT * FROM generation ORDER BY generation")
    assert len(generations) == len(stored) == 3
    assert generations.to_dict("records") == stored

    individuals = tiny_run.individuals()
    stored = rows(tiny_run, "SELECT * FROM individual ORDER BY generation, rank")
    assert len(individuals) == len(stored) == 3 * 12
    for frame_row, row in zip(individuals.to_dict("records"), stored):
        for column in ("generation", "rank", "id", "born", "hash", "modules", "status",
                       "operator", "steps", "worker"):
            assert frame_row[column] == row[column] or (row[column] is None), column
        assert bits(frame_row["fitness"]) == bits(row["fitness"])
        for name, value in json.loads(row["metrics"]).items():
            assert bits(frame_row[name]) == bits(value), name
    assert len(tiny_run.individuals(generation=1)) == 12

    trials = tiny_run.trials()
    stored = rows(tiny_run, "SELECT * FROM individual_trial ORDER BY generation, rank, trial")
    assert len(trials) == len(stored) == 3 * 12 * 2
    assert [bits(x) for x in trials["fitness"]] == [bits(r["fitness"]) for r in stored]
    assert set(trials["trial"]) == {0, 1}
    assert len(tiny_run.trials(generation=2)) == 24

    operators = tiny_run.operators()
    assert operators.to_dict("records") == rows(
        tiny_run, "SELECT * FROM operator_stats ORDER BY generation, operator")


def test_the_best_is_reproduced_by_simulate(tiny_run):
    best = tiny_run.best()
    last = tiny_run.individuals(generation=2)
    assert best.generation == 2 and best.rank == 0
    assert bits(best.fitness) == bits(last["fitness"].max())
    assert best.genome.hash == last["hash"][0]
    again = molecube.simulate(best.genome, tiny_run.config.sim)
    assert bits(again.fitness) == bits(best.fitness)
    assert tiny_run.creature(best.id).genome == best.genome
    assert tiny_run.best(generation=0).generation == 0
    with pytest.raises(KeyError, match="no individual has id 999999999"):
        tiny_run.creature(999999999)


def test_a_lineage_reaches_the_first_generation(tiny_run):
    for individual in tiny_run.individuals(generation=2).itertuples():
        lineage = tiny_run.lineage(individual.id)
        assert lineage["id"].iloc[0] == individual.id
        ids = set(lineage["id"])
        for row in lineage.itertuples():
            for parent in (row.parent_a, row.parent_b):
                if not pandas.isna(parent):
                    assert parent in ids
            assert row.operator is None or row.born > 0
        assert lineage["born"].min() == 0  # back to the initial population


def test_summary_and_config(tiny_run):
    summary = tiny_run.summary
    assert summary["generations_completed"] == 3
    assert summary["finished"]
    assert summary["physics_version"] == tiny_run.physics_version
    assert bits(summary["best_fitness"]) == bits(tiny_run.generations()["best"].max())
    # The stored config is the one the run resolved: its trials' seed is the run's.
    resolved = copy.deepcopy(TINY)
    resolved["sim"]["trials"]["seed"] = 3
    assert tiny_run.config == molecube.ExperimentConfig.from_dict(resolved)
    assert tiny_run.seed == 3


def test_a_run_that_is_still_going_is_read_without_touching_it(tmp_path):
    config = dict(TINY, stop={"generations": 400})
    config_path = tmp_path / "long.pbtxt"
    config_path.write_text(molecube.ExperimentConfig.from_dict(config).to_text())
    run_dir = tmp_path / "long"
    master = subprocess.Popen([str(BIN / "molecube-master"), "--config", str(config_path),
                               "--run-dir", str(run_dir), "--workers", "1"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 60
        seen = 0
        while time.time() < deadline and seen < 2:
            if (run_dir / "run.db").exists():
                try:
                    with molecube.Run(run_dir) as run:
                        seen = len(run.generations())
                except (ValueError, sqlite3.OperationalError):
                    pass  # the schema not written yet
            time.sleep(0.2)
        assert seen >= 2
        with molecube.Run(run_dir) as run:
            assert not run.summary["finished"]
            assert len(run.individuals(generation=0)) == 12
        assert master.poll() is None  # the master went on beside the reader
    finally:
        master.send_signal(signal.SIGINT)
        assert master.wait(timeout=60) == 130


def test_bad_run_dirs_are_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such run dir"):
        molecube.Run(tmp_path / "nothing")
    with pytest.raises(FileNotFoundError, match="no run.db"):
        molecube.Run(tmp_path)
    (tmp_path / "run.db").write_text("not a database")
    with pytest.raises(ValueError, match="not a molecube-evo run.db"):
        molecube.Run(tmp_path)


def test_run_experiment_refuses_bad_input(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such experiment file"):
        molecube.run_experiment(tmp_path / "missing.pbtxt", tmp_path / "run")
    bad = tmp_path / "bad.pbtxt"
    bad.write_text("population_size: 1\n")
    with open(os.devnull, "w") as quiet:
        with pytest.raises(ValueError, match="population_size"):
            molecube.run_experiment(bad, tmp_path / "run", log=quiet)


def test_ctrl_c_stops_the_run_and_resume_finishes_it(tmp_path):
    # A script that runs an experiment, as a user's would; SIGINT is Ctrl-C.
    config = dict(TINY, stop={"generations": 40})
    run_dir = tmp_path / "run"
    script = tmp_path / "script.py"
    script.write_text(textwrap.dedent(f"""
        import molecube
        config = molecube.ExperimentConfig.from_dict({config!r})
        molecube.run_experiment(config, {str(run_dir)!r}, workers=2)
    """))
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    user = subprocess.Popen([sys.executable, str(script)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while time.time() < deadline:
        if (run_dir / "run.db").exists():
            try:
                with molecube.Run(run_dir) as run:
                    if len(run.generations()) >= 2:
                        break
            except (ValueError, sqlite3.OperationalError):
                pass
        time.sleep(0.2)
    user.send_signal(signal.SIGINT)
    out, err = user.communicate(timeout=90)
    assert user.returncode != 0
    assert "KeyboardInterrupt" in err
    assert "stopp" in out.lower() or "interrupt" in out.lower() or "signal" in out.lower(), out
    # Nothing of the run is left running.
    left = subprocess.run(["pgrep", "-f", str(run_dir)], capture_output=True, text=True)
    assert left.stdout.strip() == "", left.stdout
    with molecube.Run(run_dir) as run:
        stopped_at = len(run.generations())
        assert 2 <= stopped_at < 40
    with open(os.devnull, "w") as quiet:
        run = molecube.run_experiment(molecube.ExperimentConfig.from_dict(config), run_dir,
                                      workers=2, resume=True, log=quiet)
    assert len(run.generations()) == 40
    assert run.summary["finished"]
    run.close()


def test_a_map_elites_archive_is_reports(tmp_path):
    config = molecube.ExperimentConfig.from_file(ROOT / "experiments" / "qd-quick.pbtxt")
    config = config.replace(population_size=16, stop={"generations": 3},
                            sim={"rest_s": 1, "motion_s": 2})
    with open(os.devnull, "w") as quiet:
        run = molecube.run_experiment(config, tmp_path / "qd", workers=2, log=quiet)
    archive = run.archive()
    figures = run.archive_figures()
    assert len(figures) == 3
    assert figures["occupied"].iloc[-1] == len(archive) > 0
    assert set(archive.columns) >= {"cell", "bin_module_count", "bin_longest_limb", "id",
                                    "fitness", "genome"}
    # molecube-master report rebuilds the same archive into archive.csv.
    subprocess.run([str(BIN / "molecube-master"), "report", "--run-dir", str(run.dir)],
                   check=True, capture_output=True)
    lines = (run.dir / "archive.csv").read_text().splitlines()
    header = lines[0].split(",")
    report = [dict(zip(header, line.split(","))) for line in lines[1:]]
    report = [r for r in report if r.get("id")]
    assert sorted(int(r["id"]) for r in report) == sorted(archive["id"])
    for row in archive.itertuples():
        assert row.genome.hash == row.hash
        again = molecube.simulate(row.genome, run.config.sim)
        assert bits(again.fitness) == bits(row.fitness)
        break  # one elite re-evaluated: the rest are the same path
    run.close()


def test_a_generational_run_has_no_archive(tiny_run):
    with pytest.raises(ValueError, match="GENERATIONAL run has no archive"):
        tiny_run.archive()


def test_a_campaign_is_its_runs(tmp_path):
    config_path = tmp_path / "tiny.pbtxt"
    config_path.write_text(molecube.ExperimentConfig.from_dict(TINY).to_text())
    subprocess.run([str(BIN / "molecube-master"), "campaign", "--config", str(config_path),
                    "--seeds", "2", "--run-dir", str(tmp_path / "camp"), "--workers", "2"],
                   check=True, capture_output=True)
    campaign = molecube.Campaign(tmp_path / "camp")
    runs = campaign.runs()
    assert list(runs["seed"]) == [1, 2]
    assert set(runs["config"]) == {"tiny"}
    assert list(runs["generations"]) == [3, 3]
    generations = campaign.generations()
    assert len(generations) == 6
    with campaign.run("tiny", 2) as run:
        assert run.seed == 2
        mine = generations[generations["seed"] == 2].drop(columns=["config", "seed"])
        assert mine.reset_index(drop=True).equals(run.generations())
    with pytest.raises(KeyError, match="tiny-seed-1, tiny-seed-2"):
        campaign.run("tiny", 3)
    with pytest.raises(FileNotFoundError, match="no run dir in it"):
        molecube.Campaign(tmp_path)


def test_an_older_run_dir_is_named_with_what_reads_it(tmp_path):
    # run.db of schema 3, copied: opening it must not touch the fixture.
    import shutil
    shutil.copytree(ROOT / "tests" / "fixtures" / "run-store" / "v3", tmp_path / "v3")
    with pytest.raises(ValueError, match="run.db schema 3, and this package reads schema"):
        molecube.Run(tmp_path / "v3")
