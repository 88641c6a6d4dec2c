// The joint-space mass matrix of a tree, factorised without fill-in:
// M = Lᵀ D L, L unit lower triangular, D diagonal (Featherstone, "Rigid
// Body Dynamics Algorithms", 2008, §6.5, the LTDL factorisation). In
// root-body coordinates M_ij is nonzero only when coordinate i is an
// ancestor of j or j of i, each coordinate's parent being the one before it
// on the way to the root (a root's 6 coordinates form a chain). Eliminating
// from the leaves up keeps that pattern, so L is as sparse as M.
//
// What the solver gains: for a row J whose coordinates are one body's path
// to the root (or two such paths), y = L⁻ᵀ Jᵀ is nonzero on those
// coordinates only, and J M⁻¹ Kᵀ = yᵀ D⁻¹ z for two rows' y and z. A row
// then costs its own coordinates in Gauss-Seidel, not all n of the tree
// (articulated_solver.h), and nobody forms M⁻¹ Jᵀ.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace molecube::sim {

class TreeFactor {
 public:
  // Factorises `mass` (symmetric, n x n, with the pattern above for
  // parent[k], the parent coordinate of k, -1 at a root; a parent comes
  // before its child). Only the lower triangle is read. False when a pivot
  // is not positive (or not a number): the matrix is not positive
  // definite, which a finite state's mass matrix always is, so the state
  // has diverged; the factor is then not to be used.
  [[nodiscard]] bool Compute(const Eigen::MatrixXd& mass, const std::vector<int>& parent);

  int Size() const { return static_cast<int>(parent_.size()); }
  double Diagonal(int k) const { return diagonal_(k); }

  // x ← M⁻¹ x.
  void Solve(Eigen::VectorXd* x) const;
  // x ← L⁻ᵀ x for x nonzero only on `support` (coordinates closed under
  // parents, in descending order), where the result is nonzero too. x has
  // n rows (a vector, or several columns solved at once); only the
  // support's rows are touched.
  template <typename Matrix>
  void TransposeSolve(const std::vector<int>& support, Matrix* x) const {
    for (int i : support)
      for (int j = parent_[static_cast<size_t>(i)]; j >= 0; j = parent_[static_cast<size_t>(j)])
        x->row(j) -= lower_(i, j) * x->row(i);
  }
  // x ← L⁻¹ x (dense).
  void LowerSolve(Eigen::VectorXd* x) const;
  // x ← L x (dense): with y = L⁻ᵀ Jᵀ, a row's J v is yᵀ (L v).
  void LowerMultiply(Eigen::VectorXd* x) const;

 private:
  Eigen::MatrixXd lower_;  // L below the diagonal (row k, column: an ancestor of k)
  Eigen::VectorXd diagonal_;
  std::vector<int> parent_;
};

}  // namespace molecube::sim
