"""CreatureEnv: one creature stepped a control tick at a time, its motors
commanded from Python, with the Gymnasium interface (reset, step, spaces)
and without needing gymnasium."""
import numpy

from molecube._molecube import Genome, SimConfig, _Env

__all__ = ["Box", "CreatureEnv"]

PER_JOINT = ("angle", "velocity", "gravity_x", "gravity_y", "gravity_z", "task_0", "task_1")
CONNECTOR_SENSORS = ("touching", "latched")


class Box:
    """A box of real vectors, as gymnasium.spaces.Box describes one."""

    def __init__(self, low, high, shape):
        self.shape = tuple(shape)
        self.dtype = numpy.float64
        self.low = numpy.broadcast_to(numpy.asarray(low, dtype=numpy.float64), self.shape).copy()
        self.high = numpy.broadcast_to(numpy.asarray(high, dtype=numpy.float64), self.shape).copy()

    def sample(self, rng=None):
        rng = numpy.random.default_rng() if rng is None else rng
        low = numpy.where(numpy.isfinite(self.low), self.low, -1.0)
        high = numpy.where(numpy.isfinite(self.high), self.high, 1.0)
        return rng.uniform(low, high)

    def contains(self, x):
        x = numpy.asarray(x)
        return x.shape == self.shape and bool(numpy.all(x >= self.low) and numpy.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, float64)"


class CreatureEnv:
    """The genome's body in the sim config's world, driven from outside.

    reset() builds the world of a trial and runs the rest phase (the motors
    hold their rest angles); each step(action) then commands every joint's
    motor (rad/s, in joint order, clamped to the action space) for one
    control tick. The observation is what a NEURAL controller reads at the
    tick: [time_s, then per joint: angle, velocity (the encoder's, since the
    last tick), gravity x, y, z (in the joint's frame), task sensor 0, 1,
    and with connectors touching and latched (0 or 1)] (observation_names).
    With connectors the action goes on with each joint's molecube's latch
    command (on above 0.5). The reward is the task's progress over the tick,
    so that the rewards of an episode add up to the trial's fitness; the
    episode is truncated at the end of the motion phase (info["result"]
    then holds the trial's Result) and terminated when the simulation is
    not sane (UNSTABLE; its fitness is 0).

    The genome's controller genes are not used: the EXTERNAL controller takes
    its place, allowed the same velocities, so that the commands a genome's
    own controller gave (simulate(..., record=True).trajectory.commands)
    replayed here give its fitness bit for bit.
    """

    metadata = {"render_modes": []}

    def __init__(self, genome, sim_config=None):
        if not isinstance(genome, Genome):
            raise TypeError(f"CreatureEnv: genome must be a molecube.Genome, not "
                            f"{type(genome).__name__}")
        sim = SimConfig.from_dict({"controller": genome.controller}) if sim_config is None \
            else sim_config
        self._env = _Env(genome, sim)
        self.sim_config = self._env.sim_config
        joints = self._env.joints
        self.joints = joints
        limit = self._env.max_velocity
        per_joint = PER_JOINT + (CONNECTOR_SENSORS if self._env.connectors else ())
        if self._env.connectors:
            # Each joint's velocity, then each joint's latch (on above 0.5).
            self.action_space = Box([-limit] * joints + [0.0] * joints,
                                    [limit] * joints + [1.0] * joints, (2 * joints,))
        else:
            self.action_space = Box(-limit, limit, (joints,))
        size = 1 + len(per_joint) * joints
        self.observation_space = Box(-numpy.inf, numpy.inf, (size,))
        self.observation_names = ["time_s"] + [f"joint_{j}.{name}" for j in range(joints)
                                               for name in per_joint]
        self.control_period_s = self._env.control_period_s
        self._trial = 0

    def reset(self, seed=None, options=None):
        """Starts an episode: trial options["trial"], else seed modulo the
        config's trial count, else 0 (the nominal physics); returns
        (observation, info). A creature that is not sane while resting ends
        its episode there: info["result"] is then its UNSTABLE Result, and
        step() refuses to go on."""
        trials = self.sim_config.trial_count
        if options and "trial" in options:
            trial = int(options["trial"])
        elif seed is not None:
            trial = int(seed) % trials
        else:
            trial = 0
        observation, ended = self._env.reset(trial)
        self._trial = trial
        info = {"trial": trial, "time_s": 0.0}
        if ended is not None:
            # Not sane while resting (UNSTABLE): there is nothing to step.
            info["result"] = ended
        return observation, info

    def step(self, action):
        """One control tick under these commands: (observation, reward,
        terminated, truncated, info)."""
        observation, reward, terminated, truncated, info = self._env.step(
            numpy.asarray(action, dtype=numpy.float64))
        info["trial"] = self._trial
        return observation, reward, terminated, truncated, info

    def close(self):
        pass
