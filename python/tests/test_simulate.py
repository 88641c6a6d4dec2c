"""simulate and evaluate_many: the workers' simulator, equal to molecube-sim
bit for bit, deterministic over threads, and free of the GIL while it runs."""
import struct
import threading
import time

import pytest

import molecube
from conftest import ROOT, run_sim

CONTROLLERS = ["SINE", "NEURAL", "CPG"]
EXAMPLES = sorted((ROOT / "examples").glob("*.pbtxt"))


def bits(x):
    return struct.pack("<d", x)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_an_example_is_molecube_sims_bit_for_bit(path):
    creature = molecube.Creature.load(path)
    result = molecube.simulate(creature.genome, creature.sim_config)
    out = run_sim(path)
    assert result.status == out["status"] == "OK"
    assert bits(result.fitness) == bits(out["fitness"])
    if creature.fitness is not None:  # a creature file: the fitness its run stored
        assert bits(result.fitness) == bits(creature.fitness)
    assert len(result.trials) == len(out["trials"])
    for mine, theirs in zip(result.trials, out["trials"]):
        assert bits(mine.fitness) == bits(theirs["fitness"])
        for name, value in mine.metrics.items():
            assert bits(value) == bits(theirs[name]), name


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_random_creatures_are_molecube_sims_bit_for_bit(controller, short_sim_file, tmp_path):
    config_file = short_sim_file(controller)
    config = molecube.SimConfig.from_file(str(config_file))
    genomes = [molecube.Genome.random(2 + i % 9, seed=500 + i, sim_config=config)
               for i in range(20)]
    mine = molecube.evaluate_many(genomes, config, threads=2)
    for i, (genome, result) in enumerate(zip(genomes, mine)):
        path = tmp_path / f"creature-{i}.json"
        path.write_text(genome.to_json())
        theirs = run_sim(path, "--sim-config", config_file)
        assert theirs["genome_hash"] == genome.hash
        assert result.status == theirs["status"], path
        assert bits(result.fitness) == bits(theirs["fitness"]), path
        assert [bits(t.fitness) for t in result.trials] == \
            [bits(t["fitness"]) for t in theirs["trials"]], path
        alone = molecube.simulate(genome, config)
        assert bits(alone.fitness) == bits(result.fitness)


def test_evaluate_many_does_not_depend_on_the_threads(short_sim_file):
    config = molecube.SimConfig.from_file(str(short_sim_file("NEURAL")))
    genomes = [molecube.Genome.random(3 + i % 7, seed=900 + i, sim_config=config)
               for i in range(24)]
    runs = [molecube.evaluate_many(genomes, config, threads=n) for n in (1, 2, 3, 8)]
    for results in runs[1:]:
        assert [bits(r.fitness) for r in results] == [bits(r.fitness) for r in runs[0]]
        assert [r.metrics for r in results] == [r.metrics for r in runs[0]]
        assert [r.steps for r in results] == [r.steps for r in runs[0]]
    assert molecube.evaluate_many([], config) == []


def test_one_trial_is_that_trial_of_the_whole(short_sim_file):
    config = molecube.SimConfig.from_file(str(short_sim_file("CPG")))
    genome = molecube.Genome.random(6, seed=4, sim_config=config)
    whole = molecube.simulate(genome, config)
    assert len(whole.trials) == 2
    for k in range(2):
        one = molecube.simulate(genome, config, trial=k)
        assert one.trials == []
        assert bits(one.fitness) == bits(whole.trials[k].fitness)
    assert bits(whole.fitness) == bits(min(t.fitness for t in whole.trials))
    with pytest.raises(ValueError, match="trial = 2"):
        molecube.simulate(genome, config, trial=2)


def test_an_invalid_genome_is_an_invalid_result():
    genome = molecube.Genome.random(5, seed=2)
    result = molecube.simulate(genome, molecube.SimConfig.from_dict({"controller": "NEURAL"}))
    assert result.status == "INVALID"
    assert "controller" in result.reason
    assert result.fitness == 0.0


def test_bad_arguments_are_named():
    genome = molecube.Genome.random(3, seed=1)
    with pytest.raises(TypeError, match="molecube.Genome"):
        molecube.simulate("genome.json")
    with pytest.raises(TypeError, match=r"genomes\[1\]"):
        molecube.evaluate_many([genome, 3], molecube.SimConfig())
    with pytest.raises(ValueError, match="threads = 0"):
        molecube.evaluate_many([genome], molecube.SimConfig(), threads=0)


def test_a_simulation_leaves_the_gil_to_other_threads():
    # A default evaluation of 20 s simulated takes a good fraction of a
    # second. Were the GIL held through it, this thread could not wake from
    # its 10 ms sleep before the simulation had returned.
    genome = molecube.Genome.random(30, seed=8)
    started = threading.Event()
    returned = []

    def run():
        started.set()
        molecube.simulate(genome)
        returned.append(time.perf_counter())

    worker = threading.Thread(target=run)
    worker.start()
    started.wait()
    time.sleep(0.01)
    woke = time.perf_counter()
    worker.join()
    assert woke < returned[0] - 0.05, (woke, returned[0])
