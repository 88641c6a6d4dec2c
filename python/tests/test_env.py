"""CreatureEnv and simulate(record=True): a creature stepped from Python is
the simulator's creature, tick for tick and bit for bit."""
import struct
import subprocess

import numpy
import pytest

import molecube
from conftest import BIN, ROOT

CONTROLLERS = ["SINE", "NEURAL", "CPG"]


def bits(x):
    return struct.pack("<d", x)


def short(controller):
    return molecube.SimConfig.from_dict({
        "controller": controller, "rest_s": 1, "motion_s": 3, "max_modules": 10,
        "trials": {"count": 2, "friction_range": 0.05, "rest_angle_deg": 2}})


def replay(genome, sim, trial):
    """The commands the genome's own controller gave in `trial`, given again
    through CreatureEnv: the episode's result and its rewards."""
    recorded = molecube.simulate(genome, sim, trial=trial, record=True)
    env = molecube.CreatureEnv(genome, sim)
    observation, info = env.reset(options={"trial": trial})
    assert info["trial"] == trial
    t = recorded.trajectory
    rewards, steps = [], 0
    actions = t.commands[t.motion]
    if env.action_space.shape[0] == 2 * env.joints:  # with connectors, the latches too
        actions = numpy.hstack([actions, t.latches[t.motion]])
    for action, time_s in zip(actions, t.time_s[t.motion]):
        assert observation[0] == pytest.approx(time_s, abs=1e-12)
        observation, reward, terminated, truncated, info = env.step(action)
        rewards.append(reward)
        steps += 1
        if terminated or truncated:
            break
    return recorded, info, rewards, steps


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_replayed_commands_give_the_fitness_bit_for_bit(controller):
    sim = short(controller)
    for i in range(8):
        genome = molecube.Genome.random(2 + i, seed=40 + i, sim_config=sim)
        for trial in (0, 1):
            recorded, info, rewards, steps = replay(genome, sim, trial)
            assert steps == recorded.trajectory.motion.sum()
            result = info["result"]
            assert result.status == recorded.status
            assert bits(result.fitness) == bits(recorded.fitness), (genome, trial)
            assert result.metrics == recorded.metrics
            assert sum(rewards) == pytest.approx(result.fitness, abs=1e-9)


def test_the_examples_replay_bit_for_bit():
    for path in sorted((ROOT / "examples").glob("*.pbtxt")):
        creature = molecube.Creature.load(path)
        sim = creature.sim_config or molecube.SimConfig()
        recorded, info, _, _ = replay(creature.genome, sim, 0)
        assert bits(info["result"].fitness) == bits(recorded.fitness), path


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_recording_changes_no_bit(controller):
    sim = short(controller)
    for i in range(6):
        genome = molecube.Genome.random(3 + i, seed=70 + i, sim_config=sim)
        plain = molecube.simulate(genome, sim)
        recorded = molecube.simulate(genome, sim, record=True)
        assert bits(plain.fitness) == bits(recorded.fitness)
        assert [bits(t.fitness) for t in plain.trials] == [bits(t.fitness) for t in recorded.trials]
        one = molecube.simulate(genome, sim, trial=1, record=True)
        assert bits(one.fitness) == bits(plain.trials[1].fitness)


def test_a_trajectory_has_a_row_per_tick():
    sim = short("NEURAL")
    genome = molecube.Genome.random(6, seed=5, sim_config=sim)
    t = molecube.simulate(genome, sim, record=True).trajectory
    period = 1 / 60  # the default control rate
    ticks = round((1 + 3) / period)
    groups, joints = t.group_positions.shape[1], t.joint_angles.shape[1]
    assert t.time_s.shape == (ticks,)
    assert t.com.shape == (ticks, 3)
    assert t.group_quaternions.shape == (ticks, groups, 4)
    assert t.commands.shape == t.joint_velocities.shape == (ticks, joints)
    assert t.ground_contacts.shape == (ticks, groups)
    assert t.motion.sum() == round(3 / period)
    assert t.time_s[t.motion][0] == 0.0
    assert numpy.allclose(numpy.diff(t.time_s), period)
    assert numpy.allclose(numpy.linalg.norm(t.group_quaternions, axis=2), 1.0)
    assert t.ground_contacts[-1].sum() > 0  # it stands on the ground
    assert numpy.all(numpy.abs(t.commands) <= 8.0)


def test_a_random_policy_runs_an_episode():
    sim = short("SINE")
    genome = molecube.Genome.random(5, seed=9, sim_config=sim)
    env = molecube.CreatureEnv(genome, sim)
    assert env.action_space.shape == (env.joints,)
    assert env.observation_space.shape == (1 + 7 * env.joints,)
    assert len(env.observation_names) == env.observation_space.shape[0]
    rng = numpy.random.default_rng(3)
    observation, _ = env.reset(seed=1)
    total, ticks = 0.0, 0
    while True:
        observation, reward, terminated, truncated, info = env.step(env.action_space.sample(rng))
        assert env.observation_space.contains(observation)
        total += reward
        ticks += 1
        if terminated or truncated:
            break
    assert ticks == 180 or terminated
    assert total == pytest.approx(info["result"].fitness, abs=1e-9)
    # Commands past the motor's are clamped, not refused.
    env.reset()
    env.step(numpy.full(env.joints, 1e6))


def test_bad_steps_are_named():
    sim = short("SINE")
    genome = molecube.Genome.random(4, seed=2, sim_config=sim)
    env = molecube.CreatureEnv(genome, sim)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(numpy.zeros(env.joints))
    env.reset()
    with pytest.raises(ValueError, match=f"needs {env.joints} commands"):
        env.step(numpy.zeros(env.joints + 1))
    action = numpy.zeros(env.joints)
    action[1] = float("nan")
    with pytest.raises(ValueError, match=r"action\[1\] = nan"):
        env.step(action)
    with pytest.raises(ValueError, match="trial 5"):
        env.reset(options={"trial": 5})
    for _ in range(180):
        env.step(numpy.zeros(env.joints))
    with pytest.raises(RuntimeError, match="ended"):
        env.step(numpy.zeros(env.joints))


def test_external_is_refused_where_nothing_drives_it(tmp_path):
    genome = molecube.Genome.random(4, seed=2, controller="EXTERNAL")
    assert all(m["gene"] == [] for m in genome.modules)
    sim = molecube.SimConfig.from_dict({"controller": "EXTERNAL"})
    result = molecube.simulate(genome, sim)
    assert result.status == "INVALID"
    assert "driven from outside" in result.reason
    with pytest.raises(ValueError, match=r'sim.controller = "EXTERNAL"'):
        molecube.ExperimentConfig.from_dict({"sim": {"controller": "EXTERNAL"}})
    # molecube-sim and molecube-master refuse it too, naming it.
    config = tmp_path / "sim.pbtxt"
    config.write_text('controller: "EXTERNAL"\n')
    genome_file = tmp_path / "body.json"
    genome_file.write_text(genome.to_json())
    ran = subprocess.run([str(BIN / "molecube-sim"), str(genome_file), "--sim-config", str(config)],
                         capture_output=True, text=True)
    assert ran.returncode == 1 and "driven from outside" in ran.stderr
    experiment = tmp_path / "experiment.pbtxt"
    experiment.write_text('sim { controller: "EXTERNAL" }\n')
    ran = subprocess.run([str(BIN / "molecube-master"), "--config", str(experiment), "--run-dir",
                          str(tmp_path / "run")], capture_output=True, text=True)
    assert ran.returncode == 2 and 'sim.controller = "EXTERNAL"' in ran.stderr, ran.stderr
    # A CreatureEnv of an EXTERNAL genome and config is the plain case.
    env = molecube.CreatureEnv(genome, sim)
    env.reset()
    assert env.action_space.high[0] == 8.0
