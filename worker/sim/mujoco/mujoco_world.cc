// The MUJOCO representation's world: the creature's MJCF (the export's,
// worker/sim/export/export_formats.h) compiled by MuJoCo from memory, and
// stepped by it behind the same seam as the Bullet worlds, so that every
// controller and task that needs no more than a flat ground runs in it
// unchanged (docs/cross-engine.md).
//
// The motor is the DC_SERVO model, as the Bullet worlds solve it
// (worker/sim/joint_system.cc): a velocity servo on the torque-speed line.
// Each motor is one row of MuJoCo's own constraint solve, so that it is
// solved together with the contacts it pushes against: a dof friction-loss
// row whose reference is set each step (MuJoCo allows that between
// mj_step1 and mj_step2). While the servo tracks, the row is rigid towards
// the target velocity, its force bounded to the line at that velocity;
// when it cannot reach it, the row is the line itself at full voltage, a
// soft row towards +-w0 whose compliance is w0 / (T h), until the joint
// reaches the target.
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
    options.actuators = false;  // the motors are this world's rows (SetMotorRows)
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
    joint_of_dof_.assign(static_cast<size_t>(m_->nv), -1);
    for (size_t j = 0; j < dof_.size(); ++j)
      joint_of_dof_[static_cast<size_t>(dof_[j])] = static_cast<int>(j);
    target_.assign(layout.joints.size(), 0.0);
    mode_.assign(layout.joints.size(), Mode::kTrack);
    row_.assign(layout.joints.size(), -1);
    ground_ = mj_name2id(m_, mjOBJ_GEOM, "ground");
    mj_forward(m_, d_);  // the poses the observers read before the first step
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
      SetMotorRows();
      mj_step1(m_, d_);
      AimMotorRows();
      mj_step2(m_, d_);
      UpdateModes();
      // MuJoCo resets a simulation whose positions, velocities or
      // accelerations went bad, and drops the contacts beyond its buffers: this world's
      // instability, reported as non-finite poses (Group).
      for (const int warning :
           {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC, mjWARN_CONTACTFULL, mjWARN_CNSTRFULL}) {
        if (d_->warning[warning].number > 0)
          diverged_ = true;
      }
    }
    // mj_step2 leaves the bodies' poses and velocities at the step's
    // start: brought to its end, which the observers read (the contacts
    // stay the step's, which GroundContactPoints reads).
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
  enum class Mode { kTrack, kFullForward, kFullReverse };

  // Before a step: each motor's row as its mode has it. A friction-loss
  // row is symmetric, +-bound about 0; the line's bounds at the target,
  // T (+-1 - target / w0), are centred on the constant -T target / w0,
  // applied beside the row. Its regularisation R = (1 - imp) / imp times
  // the joint's dof_invweight0 (MuJoCo's efc_diagApprox for the row):
  // rigid (MuJoCo's stiffest impedance) while tracking, exactly
  // w0 / (T h) at full voltage.
  void SetMotorRows() {
    const double h = m_->opt.timestep;
    const double stall = config_.motor_max_torque_nm;
    const double w0 = config_.motor.no_load_speed_rad_s;
    for (size_t j = 0; j < dof_.size(); ++j) {
      const int k = dof_[j];
      double impedance = mjMAXIMP;
      if (mode_[j] == Mode::kTrack) {
        m_->dof_frictionloss[k] = stall;
        d_->qfrc_applied[k] = -stall * target_[j] / w0;
      } else {
        m_->dof_frictionloss[k] = kUnbounded * stall;  // the line holds the torque
        d_->qfrc_applied[k] = 0;
        const double weight = m_->dof_invweight0[k];
        const double compliance = w0 / (stall * h);
        // MuJoCo's range of impedances: at its ends the row would be
        // stiffer or softer than the line.
        impedance = std::clamp(weight / (weight + compliance), mjMINIMP, mjMAXIMP);
      }
      mjtNum* solimp = m_->dof_solimp + ptrdiff_t{mjNIMP} * k;
      solimp[0] = solimp[1] = impedance;
    }
  }

  // Between mj_step1 and mj_step2: each row's reference acceleration,
  // which takes the joint to its velocity within the step (the target's
  // while tracking, +-w0 at full voltage).
  void AimMotorRows() {
    const double h = m_->opt.timestep;
    const double w0 = config_.motor.no_load_speed_rad_s;
    std::fill(row_.begin(), row_.end(), -1);  // this step's rows only
    for (int i = d_->ne; i < d_->ne + d_->nf; ++i) {
      if (d_->efc_type[i] != mjCNSTR_FRICTION_DOF)
        continue;
      const int j = joint_of_dof_[static_cast<size_t>(d_->efc_id[i])];
      MOLECUBE_CHECK(j >= 0, "a friction-loss row on dof {}, which no motor drives", d_->efc_id[i]);
      const size_t u = static_cast<size_t>(j);
      row_[u] = i;
      const double velocity = mode_[u] == Mode::kTrack         ? target_[u]
                              : mode_[u] == Mode::kFullForward ? w0
                                                               : -w0;
      d_->efc_aref[i] = (velocity - d_->efc_vel[i]) / h;
    }
  }

  // After a step, each motor's mode for the next one (JointSystem's
  // rule): a tracking servo whose row reached its bound runs at full
  // voltage that way, until the joint's velocity passes the target.
  void UpdateModes() {
    const double w0 = config_.motor.no_load_speed_rad_s;
    for (size_t j = 0; j < dof_.size(); ++j) {
      const double w = d_->qvel[dof_[j]];
      const double margin = 1e-9 * (w0 + std::abs(target_[j]));
      Mode& mode = mode_[j];
      switch (mode) {
        case Mode::kTrack: {
          if (row_[j] < 0)
            break;  // no row this step (a full constraint buffer: Step ends it UNSTABLE)
          const int state = d_->efc_state[row_[j]];
          if (state == mjCNSTRSTATE_LINEARNEG)  // the row pushes at +bound
            mode = Mode::kFullForward;
          else if (state == mjCNSTRSTATE_LINEARPOS)
            mode = Mode::kFullReverse;
          break;
        }
        case Mode::kFullForward:
          if (w > target_[j] + margin)
            mode = Mode::kTrack;
          break;
        case Mode::kFullReverse:
          if (w < target_[j] - margin)
            mode = Mode::kTrack;
          break;
      }
    }
  }

  // A bound on the torque of a row at full voltage that the line never
  // reaches (it gives 2 T at -w0), in stall torques.
  static constexpr double kUnbounded = 100;

  SimConfig config_;
  MujocoSpec spec_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::vector<int> body_of_group_;
  std::vector<Eigen::Vector3d> origin_of_group_;
  std::vector<int> qpos_, dof_;
  std::vector<int> joint_of_dof_;  // by dof: the joint whose motor drives it, or -1
  std::vector<double> target_;
  std::vector<Mode> mode_;
  std::vector<int> row_;  // by joint: its motor's row in the step's constraints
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
