#include "worker/sim/tree_factor.h"

#include <stdexcept>

namespace molecube::sim {

bool TreeFactor::Compute(const Eigen::MatrixXd& mass, const std::vector<int>& parent) {
  const int n = static_cast<int>(parent.size());
  if (mass.rows() != n || mass.cols() != n)
    throw std::invalid_argument(
        "TreeFactor::Compute: the mass matrix and the parents differ in size");
  parent_ = parent;
  lower_ = mass;
  // From the leaves up: eliminating k touches only k's ancestors' rows and
  // columns, all of which are ancestors of one another (no fill-in).
  for (int k = n - 1; k >= 0; --k) {
    const double pivot = lower_(k, k);
    if (!(pivot > 0))
      return false;
    for (int i = parent_[static_cast<size_t>(k)]; i >= 0; i = parent_[static_cast<size_t>(i)]) {
      const double a = lower_(k, i) / pivot;
      for (int j = i; j >= 0; j = parent_[static_cast<size_t>(j)])
        lower_(i, j) -= a * lower_(k, j);
      lower_(k, i) = a;
    }
  }
  diagonal_ = lower_.diagonal();
  return true;
}

void TreeFactor::Solve(Eigen::VectorXd* x) const {
  const int n = Size();
  for (int i = n - 1; i >= 0; --i)
    for (int j = parent_[static_cast<size_t>(i)]; j >= 0; j = parent_[static_cast<size_t>(j)])
      (*x)(j) -= lower_(i, j) * (*x)(i);
  for (int i = 0; i < n; ++i)
    (*x)(i) /= diagonal_(i);
  LowerSolve(x);
}

void TreeFactor::LowerSolve(Eigen::VectorXd* x) const {
  const int n = Size();
  for (int i = 0; i < n; ++i) {
    double sum = (*x)(i);
    for (int j = parent_[static_cast<size_t>(i)]; j >= 0; j = parent_[static_cast<size_t>(j)])
      sum -= lower_(i, j) * (*x)(j);
    (*x)(i) = sum;
  }
}

void TreeFactor::LowerMultiply(Eigen::VectorXd* x) const {
  // From the leaves up: row i reads only its ancestors, which come before
  // it and are still untouched.
  for (int i = Size() - 1; i >= 0; --i) {
    double sum = (*x)(i);
    for (int j = parent_[static_cast<size_t>(i)]; j >= 0; j = parent_[static_cast<size_t>(j)])
      sum += lower_(i, j) * (*x)(j);
    (*x)(i) = sum;
  }
}

}  // namespace molecube::sim
