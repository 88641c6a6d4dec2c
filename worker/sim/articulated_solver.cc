#include "worker/sim/articulated_solver.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace molecube::sim {

namespace {

// Iterations of the push pass (as CreatureSolver's).
constexpr int kPushIterations = 3;
// The push pass's compliance, as a share of the two bodies' free inverse
// masses 1/m_a + 1/m_b. A contact the joints nearly lock (two parts of a
// jammed mechanism) has J A⁻¹ Jᵀ near 0, and removing its penetration
// unregularised would take joint velocities without bound: 4 of 24 random
// 8-module creatures blew up at 80 iterations. With it, such a contact is
// pushed out at most at the rate a free body would be, and an ordinary one
// loses a tenth of its push.
constexpr double kPushCompliance = 0.1;

// A contact row whose J A⁻¹ Jᵀ is below this share of the bodies' free
// inverse masses is one the joints lock: its points cannot move apart or
// slide along it (a contact on a hinge's axis, say), and an impulse there
// would be huge and act on rounding alone. It is left out.
constexpr double kLockedShare = 1e-3;

}  // namespace

void RowSolver::Begin(int n) {
  n_ = n;
  row_count_ = 0;
  motor_rows_ = 0;
  contacts_.clear();
  welds_.clear();
}

SolverRow& RowSolver::NewRow() {
  if (row_count_ == rows_.size())
    rows_.emplace_back();
  SolverRow& row = rows_[row_count_++];
  row.support.clear();
  row.y.clear();
  row.target = row.push_target = row.impulse = row.push_impulse = 0;
  row.lower = row.upper = 0;
  row.inverse_mass = row.push_inverse_mass = row.free_velocity = 0;
  return row;
}

SolverRow& RowSolver::AddMotor() {
  ++motor_rows_;
  return NewRow();
}

int RowSolver::AddContact(double friction, double free_inverse_mass) {
  const int first = static_cast<int>(row_count_);
  for (int k = 0; k < 3; ++k)
    NewRow();
  contacts_.push_back({first, friction, kPushCompliance * free_inverse_mass});
  return static_cast<int>(contacts_.size()) - 1;
}

int RowSolver::AddWeld(double free_inverse_mass, double force_limit, double torque_limit,
                       double arm, const Eigen::Vector3d& press, double tip_lever) {
  const int first = static_cast<int>(row_count_);
  for (int k = 0; k < 6; ++k)
    NewRow();
  Weld& weld = welds_.emplace_back();
  weld.first_row = first;
  weld.free_inverse_mass = free_inverse_mass;
  weld.force_limit = force_limit;
  weld.torque_limit = torque_limit / arm;
  weld.press = press;
  weld.tip = tip_lever / arm;
  return static_cast<int>(welds_.size()) - 1;
}

Eigen::Vector3d RowSolver::Loaded(const Eigen::Vector3d& impulse, const Eigen::Vector3d& press) {
  return impulse - std::max(0.0, impulse.dot(press)) * press;
}

// K = Y D⁻¹ Yᵀ over the weld's six rows (which share one support), and its
// inverse on the directions the joints leave free: a weld that closes a
// loop through fewer than six joint coordinates has directions along which
// its two anchors cannot move apart anyway, where K's eigenvalue is
// rounding (kLockedShare, as a contact row's). The push pass inverts
// K + c, c its compliance, on the same directions.
void RowSolver::PrepareWeld(Weld* weld) {
  SolverRow* rows = &rows_[static_cast<size_t>(weld->first_row)];
  Eigen::Matrix<double, 6, 6> k;
  for (int i = 0; i < 6; ++i) {
    PrepareRow(*factor_, &rows[i]);
    for (int j = 0; j <= i; ++j) {
      double sum = 0;
      for (size_t e = 0; e < rows[i].support.size(); ++e)
        sum += rows[i].y[e] * rows[j].scaled[e];
      k(i, j) = k(j, i) = sum;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(k);
  const double locked = kLockedShare * weld->free_inverse_mass;
  const double compliance = kPushCompliance * weld->free_inverse_mass;
  Eigen::Matrix<double, 6, 1> inverse, push_inverse;
  for (int i = 0; i < 6; ++i) {
    const double value = eigen.eigenvalues()(i);
    const bool free = value > locked;
    inverse(i) = free ? 1.0 / value : 0.0;
    push_inverse(i) = free ? 1.0 / (value + compliance) : 0.0;
  }
  const auto& vectors = eigen.eigenvectors();
  weld->inverse = vectors * inverse.asDiagonal() * vectors.transpose();
  weld->push_inverse = vectors * push_inverse.asDiagonal() * vectors.transpose();
}

void RowSolver::SolveWeld(Weld& weld, bool push) {
  SolverRow* rows = &rows_[static_cast<size_t>(weld.first_row)];
  const std::vector<int>& support = rows[0].support;
  Eigen::Matrix<double, 6, 1> error;
  for (int i = 0; i < 6; ++i)
    error(i) = push ? rows[i].push_target : rows[i].target - rows[i].free_velocity;
  for (size_t e = 0; e < support.size(); ++e) {
    const double x = s_(support[e]);
    for (int i = 0; i < 6; ++i)
      error(i) -= rows[i].y[e] * x;
  }
  Eigen::Matrix<double, 6, 1> impulse;
  for (int i = 0; i < 6; ++i)
    impulse(i) = push ? rows[i].push_impulse : rows[i].impulse;
  Eigen::Matrix<double, 6, 1> total = impulse + (push ? weld.push_inverse : weld.inverse) * error;
  if (!push) {
    // A weld holds within its limits, no more: at a limit it is breaking.
    // What presses its faces together they carry, and they resist being
    // tipped over their edges in proportion (AddWeld).
    weld.at_limit = false;
    const Eigen::Vector3d linear = total.head<3>();
    const Eigen::Vector3d pressed = linear - Loaded(linear, weld.press);
    const Eigen::Vector3d loaded = linear - pressed;
    if (const double length = loaded.norm(); length > weld.force_limit) {
      total.head<3>() = loaded * (weld.force_limit / length) + pressed;
      weld.at_limit = true;
    }
    const Eigen::Vector3d torque = total.segment<3>(3);
    const Eigen::Vector3d twist = torque.dot(weld.press) * weld.press;
    const Eigen::Vector3d tip = torque - twist;
    const double tip_limit = weld.torque_limit + weld.tip * pressed.norm();
    const double tip_length = tip.norm(), twist_length = twist.norm();
    if (tip_length > tip_limit || twist_length > weld.torque_limit) {
      total.segment<3>(3) =
          (tip_length > tip_limit ? Eigen::Vector3d(tip * (tip_limit / tip_length)) : tip) +
          (twist_length > weld.torque_limit
               ? Eigen::Vector3d(twist * (weld.torque_limit / twist_length))
               : twist);
      weld.at_limit = true;
    }
  }
  for (int i = 0; i < 6; ++i) {
    const double change = total(i) - impulse(i);
    if (change != 0)
      Apply(rows[i], change, &s_);
    (push ? rows[i].push_impulse : rows[i].impulse) = total(i);
  }
}

void RowSolver::PrepareRow(const TreeFactor& factor, SolverRow* row) {
  row->scaled.resize(row->support.size());
  double w = 0;
  for (size_t k = 0; k < row->support.size(); ++k) {
    row->scaled[k] = row->y[k] / factor.Diagonal(row->support[k]);
    w += row->y[k] * row->scaled[k];
  }
  row->inverse_mass = w > 1e-12 ? 1.0 / w : 0.0;
}

void RowSolver::Prepare(const TreeFactor& factor) {
  factor_ = &factor;
  for (int r = 0; r < motor_rows_; ++r)
    PrepareRow(factor, &rows_[static_cast<size_t>(r)]);
  for (Weld& weld : welds_)
    PrepareWeld(&weld);
  for (Contact& contact : contacts_) {
    SolverRow* rows = &rows_[static_cast<size_t>(contact.first_row)];
    for (int c = 0; c < 3; ++c)
      PrepareRow(factor, &rows[c]);
    const double locked = kLockedShare * contact.push_compliance / kPushCompliance;
    for (int c = 0; c < 3; ++c) {
      if (!(rows[c].inverse_mass * locked < 1)) {
        rows[c].inverse_mass = 0;
        rows[c].impulse = 0;
      }
    }
    rows[0].push_inverse_mass = rows[0].inverse_mass > 0
                                    ? 1.0 / (1.0 / rows[0].inverse_mass + contact.push_compliance)
                                    : 0.0;
  }
}

void RowSolver::Solve(int iterations, Eigen::VectorXd* velocity) {
  // The warm start, within each row's limits.
  s_.setZero(n_);
  for (int r = 0; r < motor_rows_; ++r) {
    SolverRow& row = rows_[static_cast<size_t>(r)];
    row.impulse = std::clamp(row.impulse, row.lower, row.upper);
    Apply(row, row.impulse, &s_);
  }
  for (const Weld& weld : welds_) {
    for (int k = 0; k < 6; ++k) {
      const SolverRow& row = rows_[static_cast<size_t>(weld.first_row) + static_cast<size_t>(k)];
      Apply(row, row.impulse, &s_);
    }
  }
  for (const Contact& contact : contacts_) {
    SolverRow& normal_row = rows_[static_cast<size_t>(contact.first_row)];
    normal_row.impulse = std::max(normal_row.impulse, 0.0);
    for (int k = 0; k < 3; ++k) {
      const SolverRow& row = rows_[static_cast<size_t>(contact.first_row) + static_cast<size_t>(k)];
      Apply(row, row.impulse, &s_);
    }
  }

  // Motors, then the welds, then the contacts' normal rows, then their
  // friction rows (all normals first: solving each contact's friction right after its normal
  // made 6 of 288 random creatures unstable against 1).
  for (int iteration = 0; iteration < iterations; ++iteration) {
    for (int r = 0; r < motor_rows_; ++r) {
      SolverRow& row = rows_[static_cast<size_t>(r)];
      const double v = row.free_velocity + Velocity(row, s_);
      const double total =
          std::clamp(row.impulse + (row.target - v) * row.inverse_mass, row.lower, row.upper);
      Apply(row, total - row.impulse, &s_);
      row.impulse = total;
    }
    for (Weld& weld : welds_)
      SolveWeld(weld, /*push=*/false);
    for (const Contact& contact : contacts_) {
      SolverRow& row = rows_[static_cast<size_t>(contact.first_row)];
      const double v = row.free_velocity + Velocity(row, s_);
      const double total = std::max(0.0, row.impulse + (row.target - v) * row.inverse_mass);
      Apply(row, total - row.impulse, &s_);
      row.impulse = total;
    }
    for (const Contact& contact : contacts_)
      SolveFriction(contact);
  }
  factor_->LowerSolve(&s_);
  *velocity += s_;
}

// Both friction rows of a contact, in one pass over their support to read
// the velocities and one to apply the impulses, clamped together to the
// disc of radius μ N. A contact that slides gets one effective mass for both
// rows (the smaller), so that its friction opposes the sliding velocity
// (creature_solver.cc says why).
void RowSolver::SolveFriction(const Contact& contact) {
  const SolverRow& normal = rows_[static_cast<size_t>(contact.first_row)];
  SolverRow& first = rows_[static_cast<size_t>(contact.first_row) + 1];
  SolverRow& second = rows_[static_cast<size_t>(contact.first_row) + 2];
  const double limit = contact.friction * normal.impulse;
  if (!(limit > 0) && first.impulse == 0 && second.impulse == 0)
    return;
  const std::vector<int>& support = first.support;
  double v1 = first.free_velocity, v2 = second.free_velocity;
  for (size_t k = 0; k < support.size(); ++k) {
    const double s = s_(support[k]);
    v1 += first.y[k] * s;
    v2 += second.y[k] * s;
  }
  double total_1 = first.impulse - v1 * first.inverse_mass;
  double total_2 = second.impulse - v2 * second.inverse_mass;
  if (total_1 * total_1 + total_2 * total_2 > limit * limit) {
    const double mass = std::min(first.inverse_mass, second.inverse_mass);
    total_1 = first.impulse - v1 * mass;
    total_2 = second.impulse - v2 * mass;
    const double length2 = total_1 * total_1 + total_2 * total_2;
    if (length2 > limit * limit) {
      const double scale = limit > 0 ? limit / std::sqrt(length2) : 0.0;
      total_1 *= scale;
      total_2 *= scale;
    }
  }
  const double change_1 = total_1 - first.impulse, change_2 = total_2 - second.impulse;
  first.impulse = total_1;
  second.impulse = total_2;
  for (size_t k = 0; k < support.size(); ++k)
    s_(support[k]) += change_1 * first.scaled[k] + change_2 * second.scaled[k];
}

void RowSolver::Push(Eigen::VectorXd* push) {
  // Each pass starts from nothing: the push moves the bodies once and is
  // forgotten, so no impulse of it carries over to the next substep.
  s_.setZero(n_);
  for (const Contact& contact : contacts_)
    rows_[static_cast<size_t>(contact.first_row)].push_impulse = 0;
  for (const Weld& weld : welds_) {
    for (int k = 0; k < 6; ++k)
      rows_[static_cast<size_t>(weld.first_row) + static_cast<size_t>(k)].push_impulse = 0;
  }
  for (int iteration = 0; iteration < kPushIterations; ++iteration) {
    for (Weld& weld : welds_)
      SolveWeld(weld, /*push=*/true);
    for (const Contact& contact : contacts_) {
      SolverRow& row = rows_[static_cast<size_t>(contact.first_row)];
      if (row.push_target == 0 && row.push_impulse == 0)
        continue;
      const double total = std::max(
          0.0, row.push_impulse + (row.push_target - Velocity(row, s_)) * row.push_inverse_mass);
      Apply(row, total - row.push_impulse, &s_);
      row.push_impulse = total;
    }
  }
  factor_->LowerSolve(&s_);
  *push = s_;
}

}  // namespace molecube::sim
