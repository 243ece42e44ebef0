#include "mesh/surface_smoothing.h"

#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStaticPointLocator.h>

#include <Eigen/Eigenvalues>
#include <cmath>

namespace brainshift {

Eigen::Matrix3Xd movingLeastSquares(const Eigen::Matrix3Xd& X, const Eigen::Matrix3Xd& u, double sigma) {
  const Eigen::Index n = X.cols();
  if (sigma <= 0 || n < 2) return u;
  vtkNew<vtkPoints> pts;
  pts->SetNumberOfPoints(n);
  for (Eigen::Index i = 0; i < n; ++i) pts->SetPoint(i, X(0, i), X(1, i), X(2, i));
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(pts);
  vtkNew<vtkStaticPointLocator> locator;
  locator->SetDataSet(cloud);
  locator->BuildLocator();
  vtkNew<vtkIdList> near;

  Eigen::Matrix3Xd out = u;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d xi = X.col(i);
    locator->FindPointsWithinRadius(3 * sigma, xi.data(), near);
    if (near->GetNumberOfIds() < 2) continue;
    // Basis s = (1, (X_j − X_i)/σ): dimensionless, so that one threshold fits every σ.
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    Eigen::Matrix<double, 4, 3> B = Eigen::Matrix<double, 4, 3>::Zero();
    for (vtkIdType k = 0; k < near->GetNumberOfIds(); ++k) {
      const vtkIdType j = near->GetId(k);
      const Eigen::Vector3d d = (X.col(j) - xi) / sigma;
      const double w = std::exp(-0.5 * d.squaredNorm());
      Eigen::Vector4d s;
      s << 1, d;
      A.noalias() += w * s * s.transpose();
      B.noalias() += w * s * u.col(j).transpose();
    }
    // Pseudo-inverse: a direction in which the neighbours' weighted RMS spread is below
    // ~1e-3 σ carries no information about the gradient and is dropped.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(A);
    const double cut = 1e-6 * es.eigenvalues().maxCoeff();
    Eigen::Vector4d inv = Eigen::Vector4d::Zero();
    for (int k = 0; k < 4; ++k)
      if (es.eigenvalues()[k] > cut) inv[k] = 1 / es.eigenvalues()[k];
    const Eigen::Matrix4d Ainv = es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
    out.col(i) = (Ainv.row(0) * B).transpose();  // the fit at s = (1, 0): the constant a
  }
  return out;
}

}  // namespace brainshift
