// The articulated world's constraint solver: projected Gauss-Seidel over
// rows of a generalized velocity, each row solved against its own effective
// mass 1 / (J A⁻¹ Jᵀ), A the joint-space mass matrix the world factorised
// (so a contact sees the tree's mass, not one body's). Rows are motors
// (both limits), then contacts: a normal row that pushes and never pulls,
// and two friction rows clamped together to Coulomb's disc. Every row starts
// from the impulse the caller gives it (the last step's). Penetration is
// removed in a push pass of its own, on velocities that move the bodies
// this step and are then forgotten (split impulse).
//
// The caller fills each row's Jacobian, response (A⁻¹ Jᵀ), targets and
// warm-start impulse; this class owns the iterations. Rows and their
// vectors' memory are kept from step to step.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace molecube::sim {

struct SolverRow {
  Eigen::VectorXd jacobian;  // J
  std::vector<int> nonzero;  // the coordinates where J may be nonzero
  Eigen::VectorXd response;  // A⁻¹ Jᵀ: the velocity change of a unit impulse
  double target = 0;         // the velocity J q̇ should reach
  double push_target = 0;  // contacts' normal rows: the push velocity that removes the penetration
  double impulse = 0;      // in: the warm start; out: this step's
  double lower = 0, upper = 0;  // motors' limits

  // J · v over the nonzero coordinates only.
  double Dot(const Eigen::VectorXd& v) const {
    double sum = 0;
    for (int k : nonzero)
      sum += jacobian(k) * v(k);
    return sum;
  }

 private:
  friend class RowSolver;
  double inverse_mass = 0;       // 1 / (J · response); 0 for a row left out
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
  SolverRow& Motor(int m) { return rows_[static_cast<size_t>(m)]; }
  // Contact c's row k: 0 the normal, 1 and 2 the friction directions.
  SolverRow& ContactRow(int c, int k) {
    return rows_[static_cast<size_t>(contacts_[static_cast<size_t>(c)].first_row + k)];
  }
  int MotorCount() const { return motor_rows_; }
  int ContactCount() const { return static_cast<int>(contacts_.size()); }

  // Once every row is filled: effective masses, the rows the joints lock
  // left out, the warm starts added to *velocity, then `iterations` passes.
  void Solve(int iterations, Eigen::VectorXd* velocity);
  // The push velocities that remove the contacts' penetrations.
  void Push(Eigen::VectorXd* push);

 private:
  SolverRow& NewRow();
  // Both friction rows of the contact whose normal row is first_row.
  void SolveFriction(size_t first_row, double friction, Eigen::VectorXd* velocity);

  struct Contact {
    int first_row;
    double friction;
    double push_compliance;
  };
  int n_ = 0;
  std::vector<SolverRow> rows_;
  size_t row_count_ = 0;  // this step's rows are rows_[0, row_count_)
  int motor_rows_ = 0;
  std::vector<Contact> contacts_;
};

}  // namespace molecube::sim
