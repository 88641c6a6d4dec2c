// molecube.CreatureEnv's engine: one trial of a creature stepped a control
// tick at a time (worker/sim/episode.h), its motors commanded from Python
// through the EXTERNAL controller (common/controllers/external_genes.h).
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "python/bindings/bindings.h"
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "common/controller.h"
#include "common/controllers/external_genes.h"
#include "common/input_error.h"
#include "worker/sim/episode.h"

namespace py = pybind11;

namespace molecube::python {

namespace {

// The sensors a NEURAL controller reads, per joint (docs/python.md): angle,
// velocity, gravity x y z, task 0 1; with connectors also touching, latched.
constexpr int kPerJoint = 7;
constexpr int kPerJointWithConnectors = 9;

// The config with an EXTERNAL controller that may command what its own
// controller could: the rest phase's hold is clamped the same way, so the
// same commands give the same trajectory bit for bit.
SimConfig ExternalConfig(const SimConfig& sim) {
  if (sim.controller.kind() == ExternalSpec::kKind)
    return sim;
  SimConfig config = sim;
  config.controller =
      ControllerChoice::Of(ExternalSpec{GenesOf(sim.controller).MaxTargetVelocity(sim.controller)});
  return config;
}

// The genome's body, without genes.
Genome BodyOf(const Genome& genome) {
  Genome body = genome;
  body.controller = ExternalSpec::kKind;
  for (Module& module : body.modules)
    module.gene.clear();
  return body;
}

class Env {
 public:
  Env(const Genome& genome, const SimConfig& sim)
      : config_(ExternalConfig(sim)), body_(BodyOf(genome)) {
    if (std::string why = sim::WhyNotEvaluable(body_, config_, 0, true); !why.empty())
      throw InputError(fmt::format("CreatureEnv: {}", why));
    joints_ = static_cast<int>(sim::Episode(body_, config_, 0).layout().joints.size());
    connectors_ = config_.connectors.enabled;
  }

  // The first observation, and the trial's Result when it ended while
  // resting (a creature not sane: UNSTABLE), else None.
  py::tuple Reset(int trial) {
    if (trial < 0 || trial >= config_.trials.count) {
      throw InputError(fmt::format("CreatureEnv.reset: trial {} is outside 0..{}", trial,
                                   config_.trials.count - 1));
    }
    {
      py::gil_scoped_release unlocked;
      episode_ = std::make_unique<sim::Episode>(body_, config_, trial);
      // The rest phase, as an evaluation runs it: the motors hold.
      while (!episode_->ended() && !episode_->InMotion() && episode_->Step()) {
      }
    }
    score_ = 0.0;
    ticks_ = 0;
    if (episode_->ended())
      return py::make_tuple(Observation(), py::cast(episode_->Result()));
    return py::make_tuple(Observation(), py::none());
  }

  py::tuple Step(const py::array_t<double, py::array::c_style | py::array::forcecast>& action) {
    if (!episode_)
      throw std::runtime_error("CreatureEnv.step: call reset() first");
    if (episode_->ended())
      throw std::runtime_error("CreatureEnv.step: the episode has ended: call reset()");
    const int size = ActionSize();
    if (action.ndim() != 1 || action.shape(0) != size) {
      throw InputError(
          fmt::format("CreatureEnv.step: the action needs {} commands (one per "
                      "joint{}), got shape {}",
                      size, connectors_ ? ", then one latch per joint" : "", ShapeText(action)));
    }
    const double* a = action.data();
    for (int i = 0; i < size; ++i) {
      if (!std::isfinite(a[i]))
        throw InputError(fmt::format("CreatureEnv.step: action[{}] = {} is not finite", i, a[i]));
    }
    // A latch is on for a command above one half.
    std::vector<uint8_t> latches;
    for (int j = 0; connectors_ && j < joints_; ++j)
      latches.push_back(a[joints_ + j] > 0.5 ? 1 : 0);
    bool sane = true;
    {
      py::gil_scoped_release unlocked;
      episode_->SetCommands(std::span<const double>(a, static_cast<size_t>(joints_)), latches);
      // One control tick: its first step, and every step up to the next.
      do {
        sane = episode_->Step();
      } while (sane && !episode_->ended() && !episode_->AtTick());
    }
    ++ticks_;
    py::dict info;
    info["tick"] = ticks_;
    info["time_s"] = (episode_->steps() - episode_->rest_steps()) * config_.time_step_s;
    double reward = 0.0;
    if (episode_->ended()) {
      // The task's own score ends the episode: the rewards add up to it.
      const EvaluationResult result = episode_->Result();
      reward = result.fitness - score_;
      score_ = result.fitness;
      info["result"] = result;
    } else {
      const double now = episode_->ScoreSoFar();
      reward = now - score_;
      score_ = now;
    }
    const bool terminated = !sane;
    const bool truncated = sane && episode_->ended();
    return py::make_tuple(Observation(), reward, terminated, truncated, info);
  }

  int joints() const { return joints_; }
  bool connectors() const { return connectors_; }
  int ActionSize() const { return connectors_ ? 2 * joints_ : joints_; }
  int PerJoint() const { return connectors_ ? kPerJointWithConnectors : kPerJoint; }
  const SimConfig& config() const { return config_; }
  double max_velocity() const { return config_.controller.Get<ExternalSpec>().max_velocity_rad_s; }
  double control_period_s() const { return config_.control.PeriodS(); }

 private:
  static std::string ShapeText(const py::array& array) {
    std::string text = "(";
    for (py::ssize_t d = 0; d < array.ndim(); ++d)
      text += fmt::format("{}{}", d > 0 ? ", " : "", array.shape(d));
    return text + ")";
  }

  // [time_s, then per joint: angle, velocity, gravity x y z, task 0 1 (and
  // with connectors touching, latched)]: what the next tick's controller reads.
  py::array_t<double> Observation() const {
    const int per_joint = PerJoint();
    py::array_t<double> obs(1 + per_joint * joints_);
    double* o = obs.mutable_data();
    episode_->PeekSensors([&](const sim::Sensors& s) {
      o[0] = s.time_s();
      for (int j = 0; j < joints_; ++j) {
        double* x = o + 1 + static_cast<ptrdiff_t>(per_joint) * j;
        const Eigen::Vector3d gravity = s.Gravity(j);
        const std::array<double, 2> task = s.TaskSensors(j);
        x[0] = s.JointAngle(j);
        x[1] = s.JointVelocity(j);
        x[2] = gravity.x();
        x[3] = gravity.y();
        x[4] = gravity.z();
        x[5] = task[0];
        x[6] = task[1];
        if (connectors_) {
          x[7] = s.Touching(j) ? 1.0 : 0.0;
          x[8] = s.Latched(j) ? 1.0 : 0.0;
        }
      }
    });
    return obs;
  }

  SimConfig config_;
  Genome body_;
  int joints_ = 0;
  bool connectors_ = false;
  std::unique_ptr<sim::Episode> episode_;
  double score_ = 0.0;
  int ticks_ = 0;
};

}  // namespace

void BindEnv(py::module_& m) {
  py::class_<Env>(m, "_Env")
      .def(py::init<const Genome&, const SimConfig&>(), py::arg("genome"), py::arg("sim_config"))
      .def("reset", &Env::Reset, py::arg("trial"))
      .def("step", &Env::Step, py::arg("action"))
      .def_property_readonly("joints", &Env::joints)
      .def_property_readonly("connectors", &Env::connectors)
      .def_property_readonly("sim_config", &Env::config)
      .def_property_readonly("max_velocity", &Env::max_velocity)
      .def_property_readonly("control_period_s", &Env::control_period_s);
}

}  // namespace molecube::python
