#include "worker/sim/joint_system.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "common/check.h"
#include "worker/sim/solver_rows.h"

namespace molecube::sim {

void JointSystem::SideOf(int row, int side, Side* out) const {
  const btSolverConstraint& c = (*rows_)[row];
  const int id = side == 0 ? c.m_solverBodyIdA : c.m_solverBodyIdB;
  const btSolverBody& body = (*bodies_)[id];
  out->body = body.m_originalBody ? id : -1;  // the fixed ground couples nothing
  out->linear = side == 0 ? c.m_contactNormal1 : c.m_contactNormal2;
  out->angular = side == 0 ? c.m_relpos1CrossNormal : c.m_relpos2CrossNormal;
  // How a unit impulse of the row moves the body (rows::ApplyTo).
  out->moved_linear = out->linear * body.internalGetInvMass() * body.m_linearFactor;
  out->moved_angular =
      (side == 0 ? c.m_angularComponentA : c.m_angularComponentB) * body.m_angularFactor;
}

double JointSystem::Coupling(const RowSides& a, const RowSides& b) {
  double sum = 0;
  for (const Side& side_a : a) {
    for (const Side& side_b : b) {
      if (side_a.body < 0 || side_a.body != side_b.body)
        continue;
      sum += double(side_a.linear.dot(side_b.moved_linear)) +
             double(side_a.angular.dot(side_b.moved_angular));
    }
  }
  return sum;
}

bool JointSystem::HasLoop(const std::vector<std::vector<int>>& joint_rows) const {
  std::map<int, int> root;  // body -> its union-find parent
  const auto find = [&root](int body) {
    while (root.try_emplace(body, body).first->second != body)
      body = root[body] = root[root[body]];
    return body;
  };
  for (const std::vector<int>& joint : joint_rows) {
    const btSolverConstraint& row = (*rows_)[joint.front()];
    const int a = find(row.m_solverBodyIdA);
    const int b = find(row.m_solverBodyIdB);
    if (a == b)
      return true;
    root[a] = b;
  }
  return false;
}

void JointSystem::Analyse() {
  const btAlignedObjectArray<btSolverConstraint>& rows = *rows_;
  // One node per constraint, in reverse pool order: the pool follows the
  // modules depth-first, so a joint comes after the joints beyond it.
  std::vector<std::vector<int>> joint_rows;
  for (int r : holding_rows_) {
    if (joint_rows.empty() ||
        rows[joint_rows.back().front()].m_originalContactPoint != rows[r].m_originalContactPoint) {
      joint_rows.emplace_back();
    }
    joint_rows.back().push_back(r);
  }
  std::reverse(joint_rows.begin(), joint_rows.end());
  const int n = static_cast<int>(joint_rows.size());
  nodes_.assign(n, Node{});
  std::vector<std::set<int>> later(n);  // the elimination graph, edges to later nodes
  for (int i = 0; i < n; ++i) {
    nodes_[i].rows = joint_rows[i];
    const btSolverConstraint& ri = rows[joint_rows[i].front()];
    for (int j = i + 1; j < n; ++j) {
      const btSolverConstraint& rj = rows[joint_rows[j].front()];
      if (ri.m_solverBodyIdA == rj.m_solverBodyIdA || ri.m_solverBodyIdA == rj.m_solverBodyIdB ||
          ri.m_solverBodyIdB == rj.m_solverBodyIdA || ri.m_solverBodyIdB == rj.m_solverBodyIdB) {
        later[i].insert(j);
      }
    }
  }
  // Eliminating a node joins its later neighbours (the factor's fill).
  int fill = 0;
  for (int i = 0; i < n; ++i) {
    const std::vector<int> next(later[i].begin(), later[i].end());
    for (size_t a = 0; a < next.size(); ++a)
      for (size_t b = a + 1; b < next.size(); ++b)
        fill += later[next[a]].insert(next[b]).second ? 1 : 0;
    nodes_[i].below = next;
  }
#ifndef NDEBUG
  // The order's assumption, checked: without a loop of joints, the reverse
  // pool order eliminates a joint after every joint beyond it, which adds
  // no block to K's pattern. A fill there means the pool's order changed.
  MOLECUBE_CHECK(fill == 0 || HasLoop(joint_rows),
                 "the joint rows are not in depth-first pool order: the factor fills {} blocks",
                 fill);
#endif
  int first = 0;
  for (Node& node : nodes_) {
    node.lower.resize(node.below.size());
    node.first = first;
    first += static_cast<int>(node.rows.size());
  }
  sides_.resize(first);
  target_.resize(n);
  push_target_.resize(n);
  rhs_.resize(n);
  cfm_.resize(n);
}

bool JointSystem::Build(btAlignedObjectArray<btSolverConstraint>& rows,
                        btAlignedObjectArray<btSolverBody>& bodies,
                        const std::vector<MotorRow>& motors) {
  rows_ = &rows;
  bodies_ = &bodies;
  if (!TakeRows(motors))
    return false;
  FillCoupling();
  SetTargets();
  PlaceMotors(motors);
  SetMotorRows();
  if (!Factor()) {
    holding_rows_.clear();  // analyse again next time
    in_system_.assign(rows.size(), 0);
    return false;
  }
  return true;
}

bool JointSystem::TakeRows(const std::vector<MotorRow>& motors) {
  const btAlignedObjectArray<btSolverConstraint>& rows = *rows_;
  std::vector<int> holding;
  std::vector<std::pair<int, int>> row_bodies;
  in_system_.assign(rows.size(), 0);
  size_t next_motor = 0;
  for (int r = 0; r < rows.size(); ++r) {
    const bool motor = next_motor < motors.size() && motors[next_motor].row == r;
    if (motor)
      ++next_motor;
    else if (!rows::HoldsBodiesTogether(rows[r]) || rows[r].m_cfm != 0)  // no softness either
      continue;
    holding.push_back(r);
    row_bodies.emplace_back(rows[r].m_solverBodyIdA, rows[r].m_solverBodyIdB);
    in_system_[r] = 1;
  }
  if (holding.empty())
    return false;
  if (holding != holding_rows_ || row_bodies != row_bodies_) {
    holding_rows_ = holding;
    row_bodies_ = row_bodies;
    Analyse();
  }
  return true;
}

void JointSystem::FillCoupling() {
  for (const Node& node : nodes_) {
    for (size_t a = 0; a < node.rows.size(); ++a) {
      SideOf(node.rows[a], 0, &sides_[node.first + a][0]);
      SideOf(node.rows[a], 1, &sides_[node.first + a][1]);
    }
  }
  for (Node& node : nodes_) {
    const int size = static_cast<int>(node.rows.size());
    node.k_diagonal.resize(size, size);
    for (int a = 0; a < size; ++a)
      for (int b = 0; b <= a; ++b)
        node.k_diagonal(a, b) = node.k_diagonal(b, a) =
            Coupling(sides_[node.first + a], sides_[node.first + b]);
    node.k_lower.resize(node.below.size());
    for (size_t k = 0; k < node.below.size(); ++k) {
      const Node& other = nodes_[node.below[k]];
      Block& block = node.k_lower[k];
      block.resize(static_cast<int>(other.rows.size()), size);
      for (int a = 0; a < block.rows(); ++a)
        for (int b = 0; b < size; ++b)
          block(a, b) = Coupling(sides_[other.first + a], sides_[node.first + b]);
    }
  }
}

void JointSystem::SetTargets() {
  const btAlignedObjectArray<btSolverConstraint>& rows = *rows_;
  const int n = static_cast<int>(nodes_.size());
  // Bullet's rhs is the velocity error times its row's 1 / K_ii.
  for (int j = 0; j < n; ++j) {
    const int size = static_cast<int>(nodes_[j].rows.size());
    target_[j].resize(size);
    push_target_[j].resize(size);
    cfm_[j].setZero(size);
    for (int a = 0; a < size; ++a) {
      const btSolverConstraint& row = rows[nodes_[j].rows[a]];
      target_[j][a] = double(row.m_rhs) / double(row.m_jacDiagABInv);
      push_target_[j][a] = double(row.m_rhsPenetration) / double(row.m_jacDiagABInv);
    }
  }
}

void JointSystem::PlaceMotors(const std::vector<MotorRow>& motors) {
  const int n = static_cast<int>(nodes_.size());
  // The motors: where each sits in the system, and its mode's row.
  if (modes_.size() != motors.size())
    modes_.assign(motors.size(), Mode::kTrack);
  motors_.resize(motors.size());
  for (size_t m = 0; m < motors.size(); ++m) {
    Motor& motor = motors_[m];
    motor.row = motors[m];
    for (int j = 0; j < n; ++j) {
      const auto at = std::find(nodes_[j].rows.begin(), nodes_[j].rows.end(), motors[m].row);
      if (at != nodes_[j].rows.end()) {
        motor.node = j;
        motor.slot = static_cast<int>(at - nodes_[j].rows.begin());
        motor.system_row = nodes_[j].first + motor.slot;
        break;
      }
    }
  }
}

void JointSystem::SetMotorRows() {
  for (size_t m = 0; m < motors_.size(); ++m) {
    const Motor& motor = motors_[m];
    const MotorRow& row = motor.row;
    // Full voltage: impulse = T dt (+-1 - w / w0), a row towards +-w0 whose
    // compliance is w0 / (T dt).
    double velocity = row.command;
    double compliance = 0;
    if (modes_[m] != Mode::kTrack) {
      velocity = modes_[m] == Mode::kFullForward ? row.no_load_speed : -row.no_load_speed;
      compliance = row.no_load_speed / row.stall_impulse;
    }
    target_[motor.node][motor.slot] = velocity - row.start;
    push_target_[motor.node][motor.slot] = 0;  // the push pass turns no motor
    cfm_[motor.node][motor.slot] = compliance;
  }
}

bool JointSystem::Factor() {
  // A right-looking block Cholesky in place.
  const int n = static_cast<int>(nodes_.size());
  for (int j = 0; j < n; ++j) {
    Node& node = nodes_[j];
    node.diagonal = node.k_diagonal;
    for (int a = 0; a < node.diagonal.rows(); ++a)
      node.diagonal(a, a) += cfm_[j][a];
    node.lower = node.k_lower;
  }
  for (int j = 0; j < n; ++j) {
    Node& node = nodes_[j];
    // Cholesky of the (updated) diagonal block, in place, lower triangle.
    Block& l = node.diagonal;
    const int size = static_cast<int>(l.rows());
    for (int c = 0; c < size; ++c) {
      double d = l(c, c);
      for (int k = 0; k < c; ++k)
        d -= l(c, k) * l(c, k);
      if (!(d > 0))
        return false;
      d = std::sqrt(d);
      l(c, c) = d;
      for (int r = c + 1; r < size; ++r) {
        double v = l(r, c);
        for (int k = 0; k < c; ++k)
          v -= l(r, k) * l(c, k);
        l(r, c) = v / d;
      }
    }
    // Each block below: A L^-T, row by row (forward substitution).
    for (Block& block : node.lower) {
      for (int r = 0; r < block.rows(); ++r) {
        for (int c = 0; c < size; ++c) {
          double v = block(r, c);
          for (int k = 0; k < c; ++k)
            v -= block(r, k) * l(c, k);
          block(r, c) = v / l(c, c);
        }
      }
    }
    // The trailing update: A(p, q) -= L(p, j) L(q, j)^T for the nodes
    // below this one, into the diagonal or a block of the factor.
    for (size_t a = 0; a < node.below.size(); ++a) {
      Node& target = nodes_[node.below[a]];
      const Block& la = node.lower[a];
      for (size_t b = a; b < node.below.size(); ++b) {
        const Block& lb = node.lower[b];
        Block* out = &target.diagonal;
        if (b != a) {
          // L(below[b], below[a]) sits in node below[a]'s column.
          const auto slot = std::find(target.below.begin(), target.below.end(), node.below[b]) -
                            target.below.begin();
          out = &target.lower[slot];
        }
        for (int r = 0; r < lb.rows(); ++r) {
          for (int c = 0; c < la.rows(); ++c) {
            double v = 0;
            for (int k = 0; k < size; ++k)
              v += lb(r, k) * la(c, k);
            (*out)(r, c) -= v;
          }
        }
      }
    }
  }
  return true;
}

btScalar JointSystem::Solve(bool push) {
  VelocityErrors(push);
  SolveFactored();
  return ApplyImpulses(push);
}

void JointSystem::VelocityErrors(bool push) {
  const btAlignedObjectArray<btSolverConstraint>& rows = *rows_;
  btAlignedObjectArray<btSolverBody>& bodies = *bodies_;
  const int n = static_cast<int>(nodes_.size());
  // The velocity error of every row.
  for (int j = 0; j < n; ++j) {
    Vector& e = rhs_[j];
    e.resize(static_cast<int>(nodes_[j].rows.size()));
    for (int a = 0; a < e.size(); ++a) {
      const btSolverConstraint& row = rows[nodes_[j].rows[a]];
      btSolverBody& body_a = bodies[row.m_solverBodyIdA];
      btSolverBody& body_b = bodies[row.m_solverBodyIdB];
      const btScalar velocity =
          push ? rows::RowVelocity(
                     row, body_a.internalGetPushVelocity(), body_a.internalGetTurnVelocity(),
                     body_b.internalGetPushVelocity(), body_b.internalGetTurnVelocity())
               : rows::RowVelocity(row, body_a.internalGetDeltaLinearVelocity(),
                                   body_a.internalGetDeltaAngularVelocity(),
                                   body_b.internalGetDeltaLinearVelocity(),
                                   body_b.internalGetDeltaAngularVelocity());
      e[a] = (push ? push_target_[j][a] : target_[j][a]) - double(velocity);
      if (cfm_[j][a] != 0)  // a soft row: its impulse so far relaxes it
        e[a] -= cfm_[j][a] * double(push ? row.m_appliedPushImpulse : row.m_appliedImpulse);
    }
  }
}

void JointSystem::SolveFactored() {
  const int n = static_cast<int>(nodes_.size());
  // L y = e, then L^T x = y, in place. The blocks are at most 6 x 6:
  // plain loops, which cost a fraction of Eigen's general solvers here.
  for (int j = 0; j < n; ++j) {
    const Node& node = nodes_[j];
    Vector& y = rhs_[j];
    const int size = static_cast<int>(y.size());
    for (int a = 0; a < size; ++a) {
      double v = y[a];
      for (int b = 0; b < a; ++b)
        v -= node.diagonal(a, b) * y[b];
      y[a] = v / node.diagonal(a, a);
    }
    for (size_t k = 0; k < node.below.size(); ++k) {
      const Block& l = node.lower[k];
      Vector& out = rhs_[node.below[k]];
      for (int r = 0; r < l.rows(); ++r) {
        double v = 0;
        for (int c = 0; c < size; ++c)
          v += l(r, c) * y[c];
        out[r] -= v;
      }
    }
  }
  for (int j = n - 1; j >= 0; --j) {
    const Node& node = nodes_[j];
    Vector& x = rhs_[j];
    const int size = static_cast<int>(x.size());
    for (size_t k = 0; k < node.below.size(); ++k) {
      const Block& l = node.lower[k];
      const Vector& from = rhs_[node.below[k]];
      for (int c = 0; c < size; ++c) {
        double v = 0;
        for (int r = 0; r < l.rows(); ++r)
          v += l(r, c) * from[r];
        x[c] -= v;
      }
    }
    for (int a = size - 1; a >= 0; --a) {
      double v = x[a];
      for (int b = a + 1; b < size; ++b)
        v -= node.diagonal(b, a) * x[b];
      x[a] = v / node.diagonal(a, a);
    }
  }
}

btScalar JointSystem::ApplyImpulses(bool push) {
  btAlignedObjectArray<btSolverConstraint>& rows = *rows_;
  btAlignedObjectArray<btSolverBody>& bodies = *bodies_;
  const int n = static_cast<int>(nodes_.size());
  btScalar residual = 0;
  for (int j = 0; j < n; ++j) {
    for (int a = 0; a < rhs_[j].size(); ++a) {
      btSolverConstraint& row = rows[nodes_[j].rows[a]];
      btSolverBody& body_a = bodies[row.m_solverBodyIdA];
      btSolverBody& body_b = bodies[row.m_solverBodyIdB];
      const auto delta = static_cast<btScalar>(rhs_[j][a]);
      residual = btMax(residual, delta * delta);
      if (push) {
        row.m_appliedPushImpulse += delta;
        rows::ApplyPush(body_a, body_b, row, delta);
      } else {
        row.m_appliedImpulse += delta;
        rows::Apply(body_a, body_b, row, delta);
      }
    }
  }
  return residual;
}

}  // namespace molecube::sim

namespace molecube::sim {

btScalar JointSystem::SolveWithMotors() {
  // Each round switches at least one motor; a switch back and forth is cut
  // short by the limit, the last solve standing.
  constexpr int kMaxRounds = 4;
  btScalar residual = Solve(/*push=*/false);
  for (int round = 0; round < kMaxRounds; ++round) {
    saved_modes_ = modes_;  // (a member: no allocation in the step loop)
    if (!UpdateModes())
      break;
    Undo();
    SetMotorRows();
    if (!Factor()) {  // (not seen) back to the modes that factored
      modes_ = saved_modes_;
      SetMotorRows();
      Factor();
      return Solve(/*push=*/false);
    }
    residual = Solve(/*push=*/false);
  }
  return residual;
}

bool JointSystem::UpdateModes() {
  btAlignedObjectArray<btSolverConstraint>& rows = *rows_;
  btAlignedObjectArray<btSolverBody>& bodies = *bodies_;
  bool changed = false;
  for (size_t m = 0; m < motors_.size(); ++m) {
    const MotorRow& motor = motors_[m].row;
    const btSolverConstraint& row = rows[motor.row];
    btSolverBody& a = bodies[row.m_solverBodyIdA];
    btSolverBody& b = bodies[row.m_solverBodyIdB];
    const double impulse = row.m_appliedImpulse;
    const double end_velocity =
        motor.start + double(rows::RowVelocity(row, a.internalGetDeltaLinearVelocity(),
                                               a.internalGetDeltaAngularVelocity(),
                                               b.internalGetDeltaLinearVelocity(),
                                               b.internalGetDeltaAngularVelocity()));
    // The line at the commanded velocity: T dt (+-1 - command / w0).
    const double slope = motor.stall_impulse / motor.no_load_speed;
    const double forward = motor.stall_impulse - slope * motor.command;
    const double reverse = -motor.stall_impulse - slope * motor.command;
    // Single-precision velocities: a margin of float rounding.
    const double impulse_margin = 1e-5 * motor.stall_impulse;
    const double velocity_margin = 1e-5 * (motor.no_load_speed + std::abs(motor.command));
    Mode next = modes_[m];
    switch (modes_[m]) {
      case Mode::kTrack:
        if (impulse > forward + impulse_margin)
          next = Mode::kFullForward;
        else if (impulse < reverse - impulse_margin)
          next = Mode::kFullReverse;
        break;
      case Mode::kFullForward:  // holds while it falls short of the command
        if (end_velocity > motor.command + velocity_margin)
          next = Mode::kTrack;
        break;
      case Mode::kFullReverse:
        if (end_velocity < motor.command - velocity_margin)
          next = Mode::kTrack;
        break;
    }
    changed |= next != modes_[m];
    modes_[m] = next;
  }
  return changed;
}

void JointSystem::Undo() {
  btAlignedObjectArray<btSolverConstraint>& rows = *rows_;
  btAlignedObjectArray<btSolverBody>& bodies = *bodies_;
  for (size_t j = 0; j < nodes_.size(); ++j) {
    for (int a = 0; a < rhs_[j].size(); ++a) {
      btSolverConstraint& row = rows[nodes_[j].rows[a]];
      const auto delta = static_cast<btScalar>(rhs_[j][a]);
      row.m_appliedImpulse -= delta;
      rows::Apply(bodies[row.m_solverBodyIdA], bodies[row.m_solverBodyIdB], row, -delta);
    }
  }
}

}  // namespace molecube::sim
