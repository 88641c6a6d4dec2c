// The articulated world's constraint solver: projected Gauss-Seidel over
// rows of a generalized velocity, each row solved against its own effective
// mass 1 / (J M⁻¹ Jᵀ), M the joint-space mass matrix (so a contact sees the
// tree's mass, not one body's). Rows are motors (both limits), then
// contacts: a normal row that pushes and never pulls, and two friction rows
// clamped together to Coulomb's disc, and welds (connectors.h): six rows
// solved together, three for their point's velocity and three for the
// angular velocity, each triple clamped to its limit's ball. Every row starts from the impulse it
// holds (the last solve's, or the caller's warm start). Penetration is
// removed in a push pass of its own, on velocities that move the bodies
// this step and are then forgotten (split impulse).
//
// With M = Lᵀ D L (tree_factor.h) and y = L⁻ᵀ Jᵀ for each row, the velocity
// is v = v_free + L⁻¹ s with s = D⁻¹ Σ y λ, and a row's velocity is
// J v_free + yᵀ s: both the row's read of s and its impulse's update of s
// span only the row's own coordinates (a body's path to the root), not all
// n of the tree. L⁻¹ s is taken once, at the end.
//
// The caller fills each row's support, y, limits and warm-start impulse,
// then Prepare()s the rows once; before each Solve (one per substep) it
// sets their J v_free and targets. This class owns the iterations. Rows and
// their vectors' memory are kept from step to step.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "worker/sim/tree_factor.h"

namespace molecube::sim {

struct SolverRow {
  // The coordinates where J may be nonzero, closed under the tree's
  // parents, in descending order: one body's Dofs(), or two bodies' merged.
  std::vector<int> support;
  std::vector<double> y;     // L⁻ᵀ Jᵀ on the support (M = Lᵀ D L, tree_factor.h)
  double free_velocity = 0;  // J v_free
  double target = 0;         // the velocity J q̇ should reach
  // Contacts' normal rows: the push velocity that removes the penetration;
  // welds' rows: that which removes their drift.
  double push_target = 0;
  double impulse = 0;           // in: the warm start; out: the last Solve's
  double lower = 0, upper = 0;  // motors' limits

 private:
  friend class RowSolver;
  std::vector<double> scaled;    // D⁻¹ y
  double inverse_mass = 0;       // 1 / (yᵀ D⁻¹ y); 0 for a row left out
  double push_inverse_mass = 0;  // the push pass's, regularised (kPushCompliance)
  double push_impulse = 0;
};

class RowSolver {
 public:
  // A new step's rows over n coordinates: none yet.
  void Begin(int n);
  // A motor row, zeroed (add every motor before the first contact).
  SolverRow& AddMotor();
  // A contact's three rows, zeroed: its normal, then two friction
  // directions; returns the contact's index. free_inverse_mass is
  // 1/m_a + 1/m_b of its two bodies (0 for the ground's).
  int AddContact(double friction, double free_inverse_mass);
  // A weld's six rows, zeroed (add every weld before the first contact):
  // the relative velocity of its anchor along three directions, then
  // `arm` (m) times the relative angular velocity about them, so that all
  // six share the linear rows' units. Each triple's impulse is held within
  // a ball: force_limit (N*s) for the linear, torque_limit / arm for the
  // angular. free_inverse_mass as AddContact's. press (unit, or zero): the
  // direction of a linear impulse on the first body that the two faces
  // carry themselves, pressed together as a contact would be, whatever its
  // size: the force ball bounds only the rest (pull and shear). Pressed
  // with an impulse P, the faces also resist being tipped (a torque across
  // press) by P times tip_lever (m, half a face's side) beyond the torque
  // limit, as a box pressed on a table does before it lifts an edge; their
  // twist (about press) the torque limit bounds alone. Returns the weld's
  // index.
  int AddWeld(double free_inverse_mass, double force_limit, double torque_limit, double arm,
              const Eigen::Vector3d& press = Eigen::Vector3d::Zero(), double tip_lever = 0);
  // The part of a weld's linear impulse its force limit bounds: all but
  // what presses its faces together along `press` (AddWeld).
  static Eigen::Vector3d Loaded(const Eigen::Vector3d& impulse, const Eigen::Vector3d& press);
  SolverRow& WeldRow(int w, int k) {
    return rows_[static_cast<size_t>(welds_[static_cast<size_t>(w)].first_row) +
                 static_cast<size_t>(k)];
  }
  int WeldCount() const { return static_cast<int>(welds_.size()); }
  // Whether weld w's last Solve ended at a limit: it could not hold.
  bool WeldAtLimit(int w) const { return welds_[static_cast<size_t>(w)].at_limit; }
  SolverRow& Motor(int m) { return rows_[static_cast<size_t>(m)]; }
  // Contact c's row k: 0 the normal, 1 and 2 the friction directions.
  SolverRow& ContactRow(int c, int k) {
    return rows_[static_cast<size_t>(contacts_[static_cast<size_t>(c)].first_row) +
                 static_cast<size_t>(k)];
  }
  int MotorCount() const { return motor_rows_; }
  int ContactCount() const { return static_cast<int>(contacts_.size()); }

  // Once every row is filled: effective masses from `factor` (this step's
  // M, which must outlive the solves), and the rows the joints lock left
  // out.
  void Prepare(const TreeFactor& factor);
  // From each row's impulse (within its limits), `iterations` passes.
  // *velocity is the free velocity on entry, the end velocity on return.
  void Solve(int iterations, Eigen::VectorXd* velocity);
  // The push velocities that remove the contacts' penetrations (after Solve).
  void Push(Eigen::VectorXd* push);

 private:
  SolverRow& NewRow();
  struct Contact {
    int first_row;
    double friction;
    double push_compliance;
  };
  // A weld's six rows solved as one block: K = J A⁻¹ Jᵀ over them (6 x 6),
  // its pseudo-inverse without the directions the joints lock, and the
  // push pass's regularised inverse.
  struct Weld {
    int first_row = 0;
    double free_inverse_mass = 0;
    double force_limit = 0, torque_limit = 0;  // the two balls' radii, the rows' units
    Eigen::Vector3d press = Eigen::Vector3d::Zero();
    double tip = 0;  // tip_lever / arm
    Eigen::Matrix<double, 6, 6> inverse, push_inverse;
    bool at_limit = false;
  };
  void PrepareWeld(Weld* weld);
  // One pass of a weld's block: its impulses towards the rows' targets
  // (push: their push targets, on the push velocities), within the balls.
  void SolveWeld(Weld& weld, bool push);
  // A row's D⁻¹ y and effective mass.
  static void PrepareRow(const TreeFactor& factor, SolverRow* row);
  void SolveFriction(const Contact& contact);

 public:
  // yᵀ x over a row's support: J v of a row for x = L v (tree_factor.h),
  // its change for x = s, the impulses' D⁻¹ Σ y λ so far.
  static double Velocity(const SolverRow& row, const Eigen::VectorXd& x) {
    double sum = 0;
    for (size_t k = 0; k < row.support.size(); ++k)
      sum += row.y[k] * x(row.support[k]);
    return sum;
  }

 private:
  // Adds a row's impulse change to *s.
  static void Apply(const SolverRow& row, double change, Eigen::VectorXd* s) {
    for (size_t k = 0; k < row.support.size(); ++k)
      (*s)(row.support[k]) += change * row.scaled[k];
  }

  int n_ = 0;
  const TreeFactor* factor_ = nullptr;  // Prepare's
  Eigen::VectorXd s_;                   // D⁻¹ Σ y λ (Solve), then the push's (Push)
  std::vector<SolverRow> rows_;
  size_t row_count_ = 0;  // this step's rows are rows_[0, row_count_)
  int motor_rows_ = 0;
  std::vector<Contact> contacts_;
  std::vector<Weld> welds_;
};

}  // namespace molecube::sim
