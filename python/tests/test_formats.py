"""Genomes and configs: every format round-trips, random creatures are
molecube-sim's, and bad input names what was wrong."""
import pickle

import pytest

import molecube
from conftest import ROOT, run_sim

CONTROLLERS = ["SINE", "NEURAL", "CPG"]
EXPERIMENTS = sorted((ROOT / "experiments").glob("*.pbtxt"))
EXAMPLES = sorted((ROOT / "examples").glob("*.pbtxt"))


def random_genomes(controller, count=40):
    # Sizes 1..30 and seeds fixed: the same genomes every run.
    return [molecube.Genome.random(1 + (7 * i) % 30, seed=1000 + i, controller=controller)
            for i in range(count)]


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_every_format_round_trips(controller):
    for genome in random_genomes(controller):
        assert genome.validate() == ""
        assert genome.controller == controller
        assert molecube.Genome.from_json(genome.to_json()) == genome
        assert molecube.Genome.from_text(genome.to_text()) == genome
        assert molecube.Genome.from_bytes(genome.to_bytes()) == genome
        assert pickle.loads(pickle.dumps(genome)) == genome
        assert molecube.Genome.from_json(genome.to_json()).hash == genome.hash


def test_the_examples_round_trip():
    for path in EXAMPLES:
        creature = molecube.Creature.load(path)
        genome = creature.genome
        assert genome.validate(creature.sim_config) == "", path
        assert molecube.Genome.from_bytes(genome.to_bytes()) == genome, path
        assert molecube.Genome.from_json(genome.to_json()) == genome, path


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_a_random_creature_is_molecube_sims(controller, short_sim_file):
    # molecube-sim --random draws creature i from the same stream: the first
    # of seed S is Genome.random(N, seed=S).
    config_file = short_sim_file(controller)
    config = molecube.SimConfig.from_file(str(config_file))
    for modules, seed in [(1, 3), (4, 11), (7, 29), (10, 5)]:
        out = run_sim("--random", modules, "--count", 1, "--seed", seed,
                      "--sim-config", config_file)
        genome = molecube.Genome.random(modules, seed=seed, sim_config=config)
        assert genome.module_count == modules
        assert genome.hash == out["results"][0]["genome_hash"]
        assert molecube.Genome.random(modules, seed=seed, sim_config=config) == genome
        assert molecube.Genome.random(modules, seed=seed + 1, sim_config=config) != genome


def test_validate_names_the_broken_rule():
    sine = molecube.Genome.random(5, seed=2)
    assert sine.validate() == ""
    neural = molecube.SimConfig.from_dict({"controller": "NEURAL"})
    assert sine.validate(neural).startswith("controller_mismatch")
    small = molecube.SimConfig.from_dict({"max_modules": 4})
    assert sine.validate(small).startswith("too_many_modules")
    loud = molecube.Genome.from_json('{"body": "0000", "directives": [[[99, 0, 0], [0, 0, 0]]]}')
    assert loud.validate() == ("directive_out_of_range: module 0 (molecube): term 0: "
                               "amplitude_steps 99 outside [-32, 32]")


@pytest.mark.parametrize("text, named", [
    ("not json", "not valid JSON"),
    ('{"body": "zz", "directives": []}', "body"),
    ('{"body": "0000", "directives": []}', "directive_count_mismatch"),
    ('{"body": "0001", "directives": [[[1, 0, 0]]]}', "truncated_tree"),
])
def test_a_corrupt_genome_is_refused_with_its_cause(text, named):
    with pytest.raises(ValueError, match=named):
        molecube.Genome.from_json(text)


def test_corrupt_bytes_are_refused():
    with pytest.raises(ValueError, match="from_bytes"):
        molecube.Genome.from_bytes(b"\xff\xff\xff")


def test_random_refuses_what_no_config_allows():
    with pytest.raises(ValueError, match="modules = 0"):
        molecube.Genome.random(0)
    with pytest.raises(ValueError, match="FLY"):
        molecube.Genome.random(4, controller="FLY")
    with pytest.raises(ValueError, match="is not the sim config's"):
        molecube.Genome.random(4, controller="CPG", sim_config=molecube.SimConfig())


@pytest.mark.parametrize("path", EXPERIMENTS, ids=lambda p: p.stem)
def test_every_experiment_round_trips(path):
    config = molecube.ExperimentConfig.from_file(str(path))
    assert molecube.ExperimentConfig.from_text(config.to_text()) == config
    assert molecube.ExperimentConfig.from_dict(config.to_dict()) == config
    assert pickle.loads(pickle.dumps(config)) == config
    sim = config.sim
    assert molecube.SimConfig.from_text(sim.to_text()) == sim
    assert molecube.SimConfig.from_dict(sim.to_dict()) == sim
    assert sim.replace(friction=0.5) != sim
    assert sim.replace(friction=0.5).to_dict()["friction"] == 0.5
    # 64-bit fields are numbers, as the schema says (protobuf's JSON writes strings).
    assert config.to_dict()["seed"] == config.seed
    nested = sim.replace(trials={"count": 2, "friction_range": 0.1})
    assert nested.trial_count == 2
    assert nested.to_dict()["trials"]["friction_range"] == 0.1


def test_the_defaults_are_the_schemas():
    assert molecube.SimConfig() == molecube.SimConfig.from_text("")
    assert molecube.SimConfig() == molecube.SimConfig.from_dict({})
    assert molecube.ExperimentConfig() == molecube.ExperimentConfig.from_text("")
    assert molecube.ExperimentConfig().population_size == 1024


@pytest.mark.parametrize("make, named", [
    (lambda: molecube.SimConfig.from_text("friction: -1"), "friction"),
    (lambda: molecube.SimConfig.from_text("frction: 1"), "frction"),
    (lambda: molecube.SimConfig.from_dict({"frction": 1}), "frction"),
    (lambda: molecube.SimConfig.from_dict({"time_step_s": "fast"}), "time_step_s"),
    (lambda: molecube.SimConfig.from_dict({"controller": "FLY"}), "FLY"),
    (lambda: molecube.SimConfig().replace(solver_iterations=0), "solver_iterations"),
    (lambda: molecube.ExperimentConfig.from_dict({"population_size": 0}), "population_size"),
    (lambda: molecube.ExperimentConfig.from_dict({"sim": {"max_modules": 0}}), "max_modules"),
    (lambda: molecube.ExperimentConfig.from_text("kept_fraction: 2"), "kept_fraction"),
])
def test_a_bad_field_is_named(make, named):
    with pytest.raises(ValueError, match=named):
        make()


def test_a_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="nothing.pbtxt"):
        molecube.SimConfig.from_file(str(tmp_path / "nothing.pbtxt"))
    with pytest.raises(FileNotFoundError, match="nothing.pbtxt"):
        molecube.ExperimentConfig.from_file(str(tmp_path / "nothing.pbtxt"))
    with pytest.raises(FileNotFoundError, match="nothing.pbtxt"):
        molecube.Creature.load(tmp_path / "nothing.pbtxt")
