// Connectors that dock and undock (SimConfig::connectors,
// docs/reconfiguration.md): which faces can weld, which do, and the events
// of a run. Every free face of a module and every face of a free block is a
// connector; a molecube's faces latch, the others are latched onto. At a
// step's start, Update releases each weld that no molecube on it latches
// any more, then welds each latching face to the nearest free face of
// another body that it meets within the three tolerances: gap, angle and
// offset. The weld holds the two bodies in their pose of that moment; the
// world solves it as rows of its solver (articulated_world.cc) and reports
// whether it had to carry more than its limits, which breaks it.
//
// Pure geometry and bookkeeping: no Bullet, no solver. Owned by its world,
// used by its thread.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Geometry>

#include "common/evaluation.h"
#include "common/sim_config.h"

namespace molecube::sim {

// One side of a weld, and why an event happened: the evaluation result's
// own types (common/evaluation.h), so that the world's events are the
// result's without a second vocabulary. A block's index is
// CreatureWorld::AddBox's.
using FaceRef = WeldFace;
using WeldCause = WeldRecord::Cause;

struct WeldEvent {
  long step = 0;  // the world's Step() it happened in (the first is 1)
  WeldCause cause = WeldCause::kCapture;
  FaceRef latching;  // the face that latched
  FaceRef other;
  // A break's: the force (N) and torque (N*m) the weld carried at its
  // limit in the step it broke; 0 for the other causes.
  double force_n = 0, torque_nm = 0;
};

// A weld as it holds now.
struct WeldState {
  FaceRef latching, other;
  int latching_body = 0, other_body = 0;
  double separation_m = 0;      // how far its two anchor points have drifted apart
  double misalignment_rad = 0;  // how far the two bodies have turned from their captured pose
  // What it carried in the last substep: force (N) at its anchor and
  // torque (N*m) about it.
  double force_n = 0, torque_nm = 0;
};

class Connectors {
 public:
  // body poses: each body's frame -> world, now.
  using Poses = std::function<const Eigen::Isometry3d&(int body)>;

  Connectors(const ConnectorSpec& spec, double module_size_m);

  // A connector on `body`: its centre and outward unit normal in the
  // body's frame. Only a face with `latches` latches (a molecube's, whose
  // module's latch command then counts); the others are latched onto.
  void AddFace(const FaceRef& ref, int body, const Eigen::Vector3d& centre,
               const Eigen::Vector3d& normal, bool latches);
  // Two modules that never weld to each other (the same module, or a
  // module and its parent: directly joined). modules: the creature's count.
  void SetJoined(std::vector<std::vector<bool>> joined) { joined_ = std::move(joined); }

  // The module's latch command, held until changed. A module whose weld
  // broke captures nothing more until its command turns off (its latch
  // trips, as an overloaded electromagnet's would, instead of grabbing
  // what it just let go of again and again); the welds it still holds hold.
  void SetLatch(int module, bool on);

  // At the start of step `step`: the releases, then the captures, each an
  // event.
  void Update(long step, const Poses& poses);

  // A weld as the solver holds it.
  struct Weld {
    int latching = 0, other = 0;         // faces, by AddFace order
    int body_a = 0, body_b = 0;          // the latching face's body, the other's
    Eigen::Vector3d anchor_a, anchor_b;  // the same point, in each body's frame at capture
    Eigen::Matrix3d rest;                // R_bᵀ R_a at capture
    // The solver's impulses at the end of the last step (its warm start):
    // linear at the anchor along world x, y, z (N*s), then angular about
    // them (N*m*s).
    std::array<double, 6> impulse{};
  };
  const std::vector<Weld>& welds() const { return welds_; }
  std::vector<Weld>& welds() { return welds_; }
  // The anchor's drift (world: a's point less b's) and the rotation
  // vector (world) from b's pose of capture to a's now.
  void Error(const Weld& weld, const Poses& poses, Eigen::Vector3d* drift,
             Eigen::Vector3d* turn) const;
  // The latching face's outward normal (world, unit) now: towards the other
  // body, whose face it presses when the two are pushed together.
  Eigen::Vector3d LatchingNormal(const Weld& weld, const Poses& poses) const;
  // Whether two bodies are welded (to each other, by any weld).
  bool Welded(int body_a, int body_b) const;
  // After the step's solve: breaks weld w, which carried its limit.
  void Break(long step, size_t weld, double force_n, double torque_nm);

  // Every module's connector sensors (by module index; modules without a
  // face read 0): touching, one of its free faces meets a face of another
  // body within the capture tolerances now, welded or not (a welded face
  // touches its partner); latched, one of its faces is welded.
  void Sense(const Poses& poses, std::vector<uint8_t>* touching,
             std::vector<uint8_t>* latched) const;

  const std::vector<WeldEvent>& events() const { return events_; }
  // substep_s: the integrator's step, over which the impulses act.
  std::vector<WeldState> States(const Poses& poses, double substep_s) const;
  const ConnectorSpec& spec() const { return spec_; }
  bool any_latch() const { return latched_count_ > 0; }

 private:
  struct Face {
    FaceRef ref;
    int body = 0;
    Eigen::Vector3d centre, normal;  // body frame
    bool latches = false;
    int weld = -1;  // the weld it is in, or -1
  };
  bool Latched(const Face& face) const;
  bool Armed(const Face& face) const;  // latched and not tripped: it may capture
  // Faces that may meet at all: on two bodies, and not of one module or of
  // two directly joined ones.
  bool MayMeet(const Face& a, const Face& b) const;
  void Release(long step);
  void Capture(long step, const Poses& poses);
  // Each face's centre and normal in the world now (world_centre_, world_normal_).
  void PlaceFaces(const Poses& poses) const;
  // Whether face f (latching) meets face g within the tolerances, at the
  // placed poses; its gap along f's normal when it does.
  bool Meets(size_t f, size_t g, double* gap) const;
  void Reindex();

  ConnectorSpec spec_;
  double capture_distance_m_, capture_offset_m_, capture_cos_;
  std::vector<Face> faces_;
  std::vector<bool> latch_;    // by module
  std::vector<bool> tripped_;  // by module: a weld of it broke since its latch was last off
  int latched_count_ = 0;
  std::vector<std::vector<bool>> joined_;
  std::vector<Weld> welds_;
  std::vector<WeldEvent> events_;
  // By face, from PlaceFaces: centre and normal, world.
  mutable std::vector<Eigen::Vector3d> world_centre_, world_normal_;
  int modules_ = 0;  // one past the largest module index of a face
};

}  // namespace molecube::sim
