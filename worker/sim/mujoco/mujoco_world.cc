// The MUJOCO representation's world: the creature's MJCF (the export's,
// worker/sim/export/export_formats.h) compiled by MuJoCo from memory, and
// stepped by it behind the same seam as the Bullet worlds, so that every
// controller and task that needs no more than a flat ground runs in it
// unchanged (docs/cross-engine.md).
//
// The motor is the DC_SERVO model: a velocity servo on the torque-speed
// line. Per physics step each joint's torque either reaches the target
// velocity within the line, applied as a damping towards it that MuJoCo's
// Euler integrator takes implicitly, or, when it cannot, is the line at
// full voltage, its back-EMF term implicit the same way.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <spdlog/spdlog.h>

#include "common/check.h"
#include "common/mutex.h"
#include "common/representations/mujoco_spec.h"
#include "worker/sim/creature_world.h"
#include "worker/sim/export/export_formats.h"

namespace molecube::sim {
namespace {

// The creature's file and its meshes in a MuJoCo virtual file system, so
// that nothing touches the disk.
class Vfs {
 public:
  Vfs() { mj_defaultVFS(vfs_.get()); }
  Vfs(const Vfs&) = delete;
  Vfs& operator=(const Vfs&) = delete;
  ~Vfs() { mj_deleteVFS(vfs_.get()); }
  void Add(const std::string& name, const std::string& bytes) {
    const int made = mj_makeEmptyFileVFS(vfs_.get(), name.c_str(), static_cast<int>(bytes.size()));
    MOLECUBE_CHECK(made == 0, "MuJoCo's VFS refused {} ({})", name, made);
    const int index = mj_findFileVFS(vfs_.get(), name.c_str());
    std::copy(bytes.begin(), bytes.end(), static_cast<char*>(vfs_->filedata[index]));
  }
  const mjVFS* get() const { return vfs_.get(); }

 private:
  std::unique_ptr<mjVFS> vfs_ = std::make_unique<mjVFS>();  // large: on the heap
};

class MujocoWorld final : public CreatureWorld {
 public:
  MujocoWorld(const CreatureLayout& layout, const SimConfig& config)
      : config_(config), spec_(config.representation.Get<MujocoSpec>()) {
    const ExportModel model = ModelOfLayout(layout, config, "creature");
    MjcfOptions options;
    options.settings = spec_;
    options.actuators = false;  // the motors are this world's (Drive)
    Vfs vfs;
    for (const ExportMesh& mesh : model.meshes)
      vfs.Add(mesh.name + ".stl", StlBytes(mesh));
    vfs.Add("creature.xml", WriteMjcf(model, "", options));
    char error[1000] = "";
    {
      // MuJoCo's parser keeps the last model it loaded in a global: one
      // compile at a time, whatever it guards itself.
      static Mutex compile;
      const MutexLock lock(compile);
      m_ = mj_loadXML("creature.xml", vfs.get(), error, sizeof error);
    }
    MOLECUBE_CHECK(m_ != nullptr, "MuJoCo did not compile the creature: {}", error);
    d_ = mj_makeData(m_);
    // One link per group (ModelOfLayout).
    body_of_group_.resize(model.links.size());
    origin_of_group_.resize(model.links.size());
    for (const ExportLink& link : model.links) {
      body_of_group_[static_cast<size_t>(link.group)] =
          mj_name2id(m_, mjOBJ_BODY, link.name.c_str());
      origin_of_group_[static_cast<size_t>(link.group)] = link.origin;
    }
    for (const Joint& joint : layout.joints) {
      const int id = mj_name2id(m_, mjOBJ_JOINT, fmt::format("m{}", joint.module).c_str());
      MOLECUBE_CHECK(id >= 0, "no MuJoCo joint for module {}", joint.module);
      qpos_.push_back(m_->jnt_qposadr[id]);
      dof_.push_back(m_->jnt_dofadr[id]);
    }
    target_.assign(layout.joints.size(), 0.0);
    gain_.assign(layout.joints.size(), 0.0);
    saturated_.assign(layout.joints.size(), 0);
    ground_ = mj_name2id(m_, mjOBJ_GEOM, "ground");
    mj_forward(m_, d_);  // the mass matrix the first step's servo reads
  }
  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;
  ~MujocoWorld() override {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }

  void SetMotorTarget(int joint, double velocity) override {
    target_[static_cast<size_t>(joint)] = velocity;
  }
  double JointAngle(int joint) const override {
    return d_->qpos[qpos_[static_cast<size_t>(joint)]];
  }
  double JointVelocity(int joint) const override {
    return d_->qvel[dof_[static_cast<size_t>(joint)]];
  }

  void Step() override {
    for (int s = 0; s < config_.solver.substeps; ++s) {
      Drive();
      mj_step(m_, d_);
      Saturate();
      // MuJoCo resets a simulation whose positions, velocities or
      // accelerations went bad, and drops the contacts beyond its buffers: this world's
      // instability, reported as non-finite poses (Group).
      for (const int warning :
           {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC, mjWARN_CONTACTFULL, mjWARN_CNSTRFULL}) {
        if (d_->warning[warning].number > 0)
          diverged_ = true;
      }
    }
    // mj_step leaves the bodies' poses and velocities at the step's start:
    // brought to its end, which the observers read (the mass matrix and
    // the contacts stay the step's, which the servo and the ground
    // contacts read).
    mj_kinematics(m_, d_);
    mj_comPos(m_, d_);
    mj_comVel(m_, d_);
  }

  GroupState Group(int group) const override {
    const int b = body_of_group_[static_cast<size_t>(group)];
    GroupState s;
    Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
    frame.translation() = Eigen::Map<const Eigen::Vector3d>(d_->xpos + ptrdiff_t{3} * b);
    frame.linear() =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d_->xmat + ptrdiff_t{9} * b);
    s.pose = frame * Eigen::Translation3d(-origin_of_group_[static_cast<size_t>(group)]);
    s.com = Eigen::Map<const Eigen::Vector3d>(d_->xipos + ptrdiff_t{3} * b);
    mjtNum velocity[6];  // angular, then linear, at the centre of mass, world axes
    mj_objectVelocity(m_, d_, mjOBJ_BODY, b, velocity, 0);
    s.angular_velocity = Eigen::Vector3d(velocity[0], velocity[1], velocity[2]);
    s.linear_velocity = Eigen::Vector3d(velocity[3], velocity[4], velocity[5]);
    if (diverged_)
      s.com = s.linear_velocity = Eigen::Vector3d::Constant(std::nan(""));
    return s;
  }

  std::vector<int> GroundContactPoints() const override {
    std::vector<int> points(body_of_group_.size(), 0);
    for (int c = 0; c < d_->ncon; ++c) {
      const mjContact& contact = d_->contact[c];
      const int other = contact.geom1 == ground_   ? contact.geom2
                        : contact.geom2 == ground_ ? contact.geom1
                                                   : -1;
      if (other < 0)
        continue;
      const int body = m_->geom_bodyid[other];
      for (size_t g = 0; g < body_of_group_.size(); ++g) {
        if (body_of_group_[g] == body)
          ++points[g];
      }
    }
    return points;
  }

 private:
  // Each motor's torque for the next physics step (the class comment). A
  // motor saturates when the servo would need more than the line: to bring
  // the joint's own inertia to the target within the step, or to hold the
  // load it met (the servo's torque in the last step, above the line). It
  // stays saturated, at full voltage, until the joint reaches the target.
  void Drive() {
    const double h = m_->opt.timestep;
    for (size_t j = 0; j < dof_.size(); ++j) {
      const int k = dof_[j];
      const double w = d_->qvel[k];
      const double inertia = d_->qM[m_->dof_Madr[k]];  // the joint's own, from the last step
      const double needed = inertia * (target_[j] - w) / h;
      const auto [low, high] = Line(w);
      int& saturated = saturated_[j];
      if (saturated != 0 && (target_[j] - w) * saturated <= 0)
        saturated = 0;  // reached the target
      if (saturated == 0 && needed > high)
        saturated = 1;
      if (saturated == 0 && needed < low)
        saturated = -1;
      if (saturated == 0) {
        gain_[j] = spec_.servo_stiffness * inertia / h;
        m_->dof_damping[k] = gain_[j];
        d_->qfrc_applied[k] = gain_[j] * target_[j];
      } else {
        // The line at full voltage, its back-EMF term implicit as damping.
        m_->dof_damping[k] = config_.motor_max_torque_nm / config_.motor.no_load_speed_rad_s;
        d_->qfrc_applied[k] = saturated * config_.motor_max_torque_nm;
      }
    }
  }

  // After a step: a servo whose torque went beyond the line saturates.
  void Saturate() {
    for (size_t j = 0; j < dof_.size(); ++j) {
      if (saturated_[j] != 0)
        continue;
      const double w = d_->qvel[dof_[j]];
      const double torque = gain_[j] * (target_[j] - w);
      const auto [low, high] = Line(w);
      saturated_[j] = torque > high ? 1 : torque < low ? -1 : 0;
    }
  }

  // The torque-speed line's bounds at joint velocity w (MotorSpec).
  std::pair<double, double> Line(double w) const {
    const double stall = config_.motor_max_torque_nm;
    const double w0 = config_.motor.no_load_speed_rad_s;
    return {-stall * (1 + w / w0), stall * (1 - w / w0)};
  }

  SimConfig config_;
  MujocoSpec spec_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::vector<int> body_of_group_;
  std::vector<Eigen::Vector3d> origin_of_group_;
  std::vector<int> qpos_, dof_;
  std::vector<double> target_, gain_;
  std::vector<int> saturated_;  // by joint: 0, or the direction the motor runs at full voltage
  int ground_ = -1;
  bool diverged_ = false;
};

std::unique_ptr<CreatureWorld> BuildMujocoWorld(const CreatureLayout& layout,
                                                const SimConfig& config,
                                                const GroundSurface* ground) {
  MOLECUBE_CHECK(ground == nullptr, "MUJOCO has the flat ground only (SimConfigError refuses)");
  MOLECUBE_CHECK(layout.creatures.size() == 1, "MUJOCO holds one creature");
  return std::make_unique<MujocoWorld>(layout, config);
}

// MuJoCo's warnings into the log, instead of into MUJOCO_LOG.TXT in the
// working directory; the ones that matter end the evaluation (Step).
void LogWarning(const char* message) {
  spdlog::debug("MuJoCo: {}", message);
}

// A MuJoCo error (an exhausted stack, say) cannot be recovered from inside
// MuJoCo: logged, then the process stops, as a failed check does (a
// worker's master sends its jobs elsewhere).
void FatalError(const char* message) {
  spdlog::critical("MuJoCo: {}", message);
  std::abort();
}

bool Register() {
  mju_user_warning = LogWarning;
  mju_user_error = FatalError;
  return RegisterWorld(MujocoSpec::kKind, BuildMujocoWorld);
}
const bool kRegistered = Register();

}  // namespace
}  // namespace molecube::sim
