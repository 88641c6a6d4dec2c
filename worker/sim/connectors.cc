#include "worker/sim/connectors.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace molecube::sim {

Connectors::Connectors(const ConnectorSpec& spec, double module_size_m)
    : spec_(spec),
      capture_distance_m_(spec.capture_distance_modules * module_size_m),
      capture_offset_m_(spec.capture_offset_modules * module_size_m),
      capture_cos_(std::cos(spec.capture_angle_deg * M_PI / 180.0)) {}

void Connectors::AddFace(const FaceRef& ref, int body, const Eigen::Vector3d& centre,
                         const Eigen::Vector3d& normal, bool latches) {
  faces_.push_back({ref, body, centre, normal.normalized(), latches, -1});
  modules_ = std::max(modules_, ref.module + 1);
  if (latches && ref.module >= static_cast<int>(latch_.size())) {
    latch_.resize(static_cast<size_t>(ref.module) + 1, false);
    tripped_.resize(latch_.size(), false);
  }
}

void Connectors::SetLatch(int module, bool on) {
  if (module >= static_cast<int>(latch_.size()))
    return;  // a module with no latching face: nothing to latch
  if (latch_[static_cast<size_t>(module)] != on)
    latched_count_ += on ? 1 : -1;
  latch_[static_cast<size_t>(module)] = on;
  if (!on)
    tripped_[static_cast<size_t>(module)] = false;
}

bool Connectors::Latched(const Face& face) const {
  return face.latches && latch_[static_cast<size_t>(face.ref.module)];
}

bool Connectors::Armed(const Face& face) const {
  return Latched(face) && !tripped_[static_cast<size_t>(face.ref.module)];
}

bool Connectors::MayMeet(const Face& a, const Face& b) const {
  if (a.body == b.body)
    return false;
  if (a.ref.module >= 0 && b.ref.module >= 0 && !joined_.empty() &&
      joined_[static_cast<size_t>(a.ref.module)][static_cast<size_t>(b.ref.module)])
    return false;
  return true;
}

void Connectors::Update(long step, const Poses& poses) {
  if (!welds_.empty())
    Release(step);
  if (latched_count_ > 0)
    Capture(step, poses);
}

void Connectors::Release(long step) {
  bool released = false;
  for (Weld& weld : welds_) {
    const Face& a = faces_[static_cast<size_t>(weld.latching)];
    const Face& b = faces_[static_cast<size_t>(weld.other)];
    if (Latched(a) || Latched(b))
      continue;
    events_.push_back({step, WeldCause::kRelease, a.ref, b.ref});
    weld.latching = -1;
    released = true;
  }
  if (released)
    Reindex();
}

void Connectors::Break(long step, size_t weld, double force_n, double torque_nm) {
  Weld& broken = welds_[weld];
  for (int side : {broken.latching, broken.other}) {
    const Face& face = faces_[static_cast<size_t>(side)];
    if (face.latches)
      tripped_[static_cast<size_t>(face.ref.module)] = true;
  }
  events_.push_back({step, WeldCause::kBreak, faces_[static_cast<size_t>(broken.latching)].ref,
                     faces_[static_cast<size_t>(broken.other)].ref, force_n, torque_nm});
  broken.latching = -1;
  Reindex();
}

// Drops the welds marked gone (latching = -1) and renumbers the faces' welds.
void Connectors::Reindex() {
  std::erase_if(welds_, [](const Weld& weld) {
    return weld.latching < 0;
  });
  for (Face& face : faces_)
    face.weld = -1;
  for (size_t w = 0; w < welds_.size(); ++w) {
    faces_[static_cast<size_t>(welds_[w].latching)].weld = static_cast<int>(w);
    faces_[static_cast<size_t>(welds_[w].other)].weld = static_cast<int>(w);
  }
}

void Connectors::PlaceFaces(const Poses& poses) const {
  world_centre_.resize(faces_.size());
  world_normal_.resize(faces_.size());
  for (size_t f = 0; f < faces_.size(); ++f) {
    const Eigen::Isometry3d& pose = poses(faces_[f].body);
    world_centre_[f] = pose * faces_[f].centre;
    world_normal_[f] = pose.linear() * faces_[f].normal;
  }
}

// The faces' normals opposed within the angle, g's centre within the gap
// of f's plane, either side, and within the offset across f's normal.
bool Connectors::Meets(size_t f, size_t g, double* gap) const {
  const Eigen::Vector3d between = world_centre_[g] - world_centre_[f];
  // Within both the gap and the offset: this far at most.
  const double reach2 =
      capture_distance_m_ * capture_distance_m_ + capture_offset_m_ * capture_offset_m_;
  if (between.squaredNorm() >= reach2 || !MayMeet(faces_[f], faces_[g]))
    return false;
  if (-world_normal_[f].dot(world_normal_[g]) < capture_cos_)
    return false;
  *gap = between.dot(world_normal_[f]);
  if (std::abs(*gap) > capture_distance_m_)
    return false;
  return (between - *gap * world_normal_[f]).norm() < capture_offset_m_;
}

// Each latching face, in AddFace order, welds to the free face it meets
// with the smallest gap.
void Connectors::Capture(long step, const Poses& poses) {
  PlaceFaces(poses);
  for (size_t f = 0; f < faces_.size(); ++f) {
    Face& face = faces_[f];
    if (face.weld >= 0 || !Armed(face))
      continue;
    int best = -1;
    double best_gap = std::numeric_limits<double>::infinity();
    for (size_t g = 0; g < faces_.size(); ++g) {
      double gap = 0;
      if (faces_[g].weld < 0 && Meets(f, g, &gap) && std::abs(gap) < best_gap) {
        best_gap = std::abs(gap);
        best = static_cast<int>(g);
      }
    }
    if (best < 0)
      continue;
    Face& other = faces_[static_cast<size_t>(best)];
    const Eigen::Isometry3d& pose_a = poses(face.body);
    const Eigen::Isometry3d& pose_b = poses(other.body);
    // The anchor: midway between the two centres, where the force acts.
    const Eigen::Vector3d anchor =
        (world_centre_[f] + world_centre_[static_cast<size_t>(best)]) / 2;
    Weld weld;
    weld.latching = static_cast<int>(f);
    weld.other = best;
    weld.body_a = face.body;
    weld.body_b = other.body;
    weld.anchor_a = pose_a.inverse() * anchor;
    weld.anchor_b = pose_b.inverse() * anchor;
    weld.rest = pose_b.linear().transpose() * pose_a.linear();
    face.weld = other.weld = static_cast<int>(welds_.size());
    welds_.push_back(weld);
    events_.push_back({step, WeldCause::kCapture, face.ref, other.ref});
  }
}

void Connectors::Sense(const Poses& poses, std::vector<uint8_t>* touching,
                       std::vector<uint8_t>* latched) const {
  touching->assign(static_cast<size_t>(modules_), 0);
  latched->assign(static_cast<size_t>(modules_), 0);
  PlaceFaces(poses);
  for (size_t f = 0; f < faces_.size(); ++f) {
    const Face& face = faces_[f];
    if (face.ref.module < 0)
      continue;
    const size_t module = static_cast<size_t>(face.ref.module);
    if (face.weld >= 0) {  // welded: in contact with its partner
      (*latched)[module] = 1;
      (*touching)[module] = 1;
      continue;
    }
    if ((*touching)[module] != 0)
      continue;
    for (size_t g = 0; g < faces_.size(); ++g) {
      double gap = 0;
      if (Meets(f, g, &gap)) {
        (*touching)[module] = 1;
        break;
      }
    }
  }
}

void Connectors::Error(const Weld& weld, const Poses& poses, Eigen::Vector3d* drift,
                       Eigen::Vector3d* turn) const {
  const Eigen::Isometry3d& a = poses(weld.body_a);
  const Eigen::Isometry3d& b = poses(weld.body_b);
  *drift = a * weld.anchor_a - b * weld.anchor_b;
  const Eigen::AngleAxisd error(Eigen::Matrix3d(a.linear() * (b.linear() * weld.rest).transpose()));
  *turn = error.angle() * error.axis();
}

Eigen::Vector3d Connectors::LatchingNormal(const Weld& weld, const Poses& poses) const {
  return poses(weld.body_a).linear() * faces_[static_cast<size_t>(weld.latching)].normal;
}

bool Connectors::Welded(int body_a, int body_b) const {
  for (const Weld& weld : welds_) {
    if ((weld.body_a == body_a && weld.body_b == body_b) ||
        (weld.body_a == body_b && weld.body_b == body_a))
      return true;
  }
  return false;
}

std::vector<WeldState> Connectors::States(const Poses& poses, double substep_s) const {
  std::vector<WeldState> states;
  for (const Weld& weld : welds_) {
    Eigen::Vector3d drift, turn;
    Error(weld, poses, &drift, &turn);
    const Eigen::Vector3d force(weld.impulse[0], weld.impulse[1], weld.impulse[2]);
    const Eigen::Vector3d torque(weld.impulse[3], weld.impulse[4], weld.impulse[5]);
    states.push_back({faces_[static_cast<size_t>(weld.latching)].ref,
                      faces_[static_cast<size_t>(weld.other)].ref, weld.body_a, weld.body_b,
                      drift.norm(), turn.norm(), force.norm() / substep_s,
                      torque.norm() / substep_s});
  }
  return states;
}

}  // namespace molecube::sim
