"""molecube-evo from Python: creatures, configs and the simulator.

The simulator is the one the workers run, linked into this module: a
fitness computed here equals molecube-sim's bit for bit. See docs/python.md.

    import molecube
    creature = molecube.Creature.load("examples/walker.pbtxt")
    result = molecube.simulate(creature.genome, creature.sim_config)
    print(result.fitness, result.metrics)
"""

import dataclasses

import numpy

from molecube._molecube import Creature, ExperimentConfig, Genome, Result, SimConfig
from molecube import _molecube
from molecube.env import CreatureEnv
from molecube.experiment import programs_dir, run_experiment
from molecube.run import Campaign, Individual, Run

__all__ = ["Campaign", "Creature", "CreatureEnv", "ExperimentConfig", "Genome", "Individual", "Result", "Run",
           "SimConfig", "Trajectory", "evaluate_many", "programs_dir", "run_experiment",
           "simulate"]


def _default_config(genome):
    # The defaults, with the genome's own controller (SimConfig() is SINE's).
    return SimConfig.from_dict({"controller": genome.controller})


@dataclasses.dataclass
class Trajectory:
    """One trial at every control tick (rest and motion), as numpy arrays of
    float64 (ground_contacts: int). G groups (the rigid bodies: a molecube's
    two halves are two), J joints (one per molecube), T ticks."""
    time_s: numpy.ndarray             # (T,): from the start of the motion, negative while resting
    com: numpy.ndarray                # (T, 3): the centre of mass (m, world)
    group_positions: numpy.ndarray    # (T, G, 3): each group's frame origin (m)
    group_quaternions: numpy.ndarray  # (T, G, 4): its rotation (w, x, y, z) from assembly
    joint_angles: numpy.ndarray       # (T, J): rad
    joint_velocities: numpy.ndarray   # (T, J): rad/s, the encoder's since the last tick
    commands: numpy.ndarray           # (T, J): rad/s, what the tick commanded the motor
    latches: numpy.ndarray            # (T, J): with connectors, its latch commands (1 on; uint8)
    ground_contacts: numpy.ndarray    # (T, G): each group's contact points with the ground

    @property
    def motion(self):
        """The motion phase's ticks (a boolean mask)."""
        return self.time_s >= 0


def simulate(genome, sim_config=None, trial=None, record=False):
    """Evaluates the genome as molecube-sim does: every trial of the sim config
    and their aggregate, or only `trial` (0 is the nominal physics).

    sim_config defaults to the defaults with the genome's controller. An
    invalid genome gives a Result with status "INVALID" and the reason; a
    trial outside the config's raises ValueError. With record=True the
    result's `trajectory` is the nominal trial's (or `trial`'s) Trajectory;
    recording changes no bit of the result.
    """
    if not isinstance(genome, Genome):
        raise TypeError(f"simulate: genome must be a molecube.Genome, not {type(genome).__name__}")
    config = _default_config(genome) if sim_config is None else sim_config
    if not record:
        return _molecube._simulate(genome, config, trial)
    result, arrays = _molecube._simulate_recorded(genome, config, trial)
    result.trajectory = Trajectory(**arrays)
    return result


def evaluate_many(genomes, sim_config, threads=None):
    """Evaluates every genome (all trials, as simulate does) on `threads` C++
    threads (default: one per core), in order. The results do not depend on
    the thread count."""
    genomes = list(genomes)
    for i, genome in enumerate(genomes):
        if not isinstance(genome, Genome):
            raise TypeError(f"evaluate_many: genomes[{i}] is a {type(genome).__name__}, "
                            "not a molecube.Genome")
    return _molecube._evaluate_many(genomes, sim_config, threads)


def _merged(base, changes):
    out = dict(base)
    for name, value in changes.items():
        if isinstance(value, dict) and isinstance(out.get(name), dict):
            out[name] = _merged(out[name], value)
        else:
            out[name] = value
    return out


def _replace(self, **fields):
    """A copy with these fields changed; a message field takes a dict, merged
    into the one it has at every depth: config.replace(time_step_s=0.01,
    trials={"count": 4})."""
    return type(self).from_dict(_merged(self.to_dict(), fields))


SimConfig.replace = _replace
ExperimentConfig.replace = _replace
