#include "vo/reprojection_error.hpp"

#include <array>
#include <cmath>

namespace slamtune::vo {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Residuals and, when asked, the Jacobians of the residual with respect to the tangent of the
// pose (rotation vector, translation) and to the world point.
bool evaluate(const StereoCamera& cam, const Observation& obs, const double* pose,
              const Eigen::Vector3d& point, double* residuals, double* pose_jacobian,
              double* point_jacobian) {
  const Eigen::Map<const Eigen::Quaterniond> q(pose);
  const Eigen::Map<const Eigen::Vector3d> t(pose + 4);
  const Eigen::Vector3d rotated = q * point;
  const Eigen::Vector3d pc = rotated + t;
  if (pc.z() <= 1e-6) return false;  // behind the camera: Ceres shortens the step
  const double inv_z = 1.0 / pc.z();
  const double u = cam.fx * pc.x() * inv_z + cam.cx;
  const int n = obs.stereo() ? 3 : 2;
  residuals[0] = (u - obs.u) * obs.inv_sigma;
  residuals[1] = (cam.fy * pc.y() * inv_z + cam.cy - obs.v) * obs.inv_sigma;
  if (obs.stereo()) residuals[2] = (u - cam.bf() * inv_z - obs.ur) * obs.inv_sigma;
  if (!pose_jacobian && !point_jacobian) return true;

  Eigen::Matrix<double, 3, 3> d_proj;  // rows u, v, uR over pc, whitened
  const double inv_z2 = inv_z * inv_z;
  d_proj << cam.fx * inv_z, 0, -cam.fx * pc.x() * inv_z2,  //
      0, cam.fy * inv_z, -cam.fy * pc.y() * inv_z2,        //
      cam.fx * inv_z, 0, (cam.bf() - cam.fx * pc.x()) * inv_z2;
  d_proj *= obs.inv_sigma;
  if (pose_jacobian) {
    // d pc / d rotation-vector = -[R p]x ; d pc / d t = I. Ambient column 6 stays zero.
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor>> j(pose_jacobian, n, 7);
    j.setZero();
    const Eigen::Matrix3d d_rot = -skew(rotated);
    j.block(0, 0, n, 3) = d_proj.topRows(n) * d_rot;
    j.block(0, 3, n, 3) = d_proj.topRows(n);
  }
  if (point_jacobian) {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> j(point_jacobian, n, 3);
    j = d_proj.topRows(n) * q.toRotationMatrix();
  }
  return true;
}

}  // namespace

PoseBlock7 to_block(const Eigen::Isometry3d& Tcw) {
  const Eigen::Quaterniond q(Tcw.rotation());
  const Eigen::Vector3d t = Tcw.translation();
  return {q.x(), q.y(), q.z(), q.w(), t.x(), t.y(), t.z()};
}

Eigen::Isometry3d from_block(const double* block) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() =
      Eigen::Quaterniond(block[3], block[0], block[1], block[2]).normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(block[4], block[5], block[6]);
  return pose;
}

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Eigen::Map<const Eigen::Quaterniond> q(x);
  const Eigen::Map<const Eigen::Vector3d> rotation_vector(delta);
  const double angle = rotation_vector.norm();
  const Eigen::Quaterniond dq =
      angle > 1e-12
          ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotation_vector / angle))
          : Eigen::Quaterniond(1.0, 0.5 * delta[0], 0.5 * delta[1], 0.5 * delta[2]).normalized();
  Eigen::Map<Eigen::Quaterniond> out(x_plus_delta);
  out = (dq * q).normalized();
  for (int i = 0; i < 3; ++i) x_plus_delta[4 + i] = x[4 + i] + delta[3 + i];
  return true;
}

bool PoseManifold::PlusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> j(jacobian);
  j.setZero();
  j.topRows<6>().setIdentity();
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const Eigen::Map<const Eigen::Quaterniond> qy(y), qx(x);
  const Eigen::AngleAxisd d(qy * qx.conjugate());
  const Eigen::Vector3d v = d.angle() * d.axis();
  for (int i = 0; i < 3; ++i) {
    y_minus_x[i] = v[i];
    y_minus_x[3 + i] = y[4 + i] - x[4 + i];
  }
  return true;
}

bool PoseManifold::MinusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> j(jacobian);
  j.setZero();
  j.leftCols<6>().setIdentity();
  return true;
}

namespace {

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// Left Jacobian of SO(3): Exp(w + d) = Exp(J(w) d) Exp(w) to first order in d.
Eigen::Matrix3d left_jacobian_so3(const Eigen::Vector3d& w) {
  const double angle2 = w.squaredNorm();
  const Eigen::Matrix3d W = skew(w);
  if (angle2 < 1e-10) return Eigen::Matrix3d::Identity() + 0.5 * W;
  const double angle = std::sqrt(angle2);
  return Eigen::Matrix3d::Identity() + (1.0 - std::cos(angle)) / angle2 * W +
         (angle - std::sin(angle)) / (angle2 * angle) * W * W;
}

}  // namespace

Eigen::Isometry3d compose_increment(const PoseReference& reference, const double* delta) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = exp_so3(Eigen::Vector3d(delta[0], delta[1], delta[2])) * reference.R0;
  pose.translation() = reference.t0 + Eigen::Vector3d(delta[3], delta[4], delta[5]);
  return pose;
}

BundleCost::BundleCost(const StereoCamera& camera, const Observation& obs,
                       const PoseReference& reference, Rows rows)
    : camera_(camera), reference_(reference), obs_(obs), rows_(rows) {}

bool BundleCost::Evaluate(double const* const* parameters, double* residuals,
                          double** jacobians) const {
  const double* delta = parameters[0];
  const Eigen::Vector3d w(delta[0], delta[1], delta[2]);
  const bool moved = w.squaredNorm() > 0.0;  // at the reference (every first evaluation) R = R0
  const Eigen::Matrix3d R = moved ? Eigen::Matrix3d(exp_so3(w) * reference_.R0) : reference_.R0;
  const Eigen::Vector3d point(parameters[1][0], parameters[1][1], parameters[1][2]);
  const Eigen::Vector3d rotated = R * point;
  const Eigen::Vector3d pc =
      rotated + reference_.t0 + Eigen::Vector3d(delta[3], delta[4], delta[5]);
  if (pc.z() <= 1e-6) return false;  // behind the camera: Ceres shortens the step
  const double inv_z = 1.0 / pc.z();
  const double u = camera_.fx * pc.x() * inv_z + camera_.cx;
  const double s = obs_.inv_sigma;
  if (rows_ == Rows::left) {
    residuals[0] = (u - obs_.u) * s;
    residuals[1] = (camera_.fy * pc.y() * inv_z + camera_.cy - obs_.v) * s;
  } else {
    residuals[0] = (u - camera_.bf() * inv_z - obs_.ur) * s;
    residuals[1] = 0.0;
  }
  if (!jacobians || (!jacobians[0] && !jacobians[1])) return true;

  // Whitened derivative of the two rows with respect to pc.
  Eigen::Matrix<double, 2, 3> d_proj;
  const double inv_z2 = inv_z * inv_z;
  if (rows_ == Rows::left)
    d_proj << camera_.fx * inv_z, 0, -camera_.fx * pc.x() * inv_z2,  //
        0, camera_.fy * inv_z, -camera_.fy * pc.y() * inv_z2;
  else
    d_proj << camera_.fx * inv_z, 0, (camera_.bf() - camera_.fx * pc.x()) * inv_z2,  //
        0, 0, 0;
  d_proj *= s;
  if (jacobians[0]) {
    // d pc / d w = -[R p]x J_l(w); d pc / d tau = I.
    Eigen::Map<Eigen::Matrix<double, 2, 6, Eigen::RowMajor>> j(jacobians[0]);
    const Eigen::Matrix3d d_rot = moved ? Eigen::Matrix3d(-skew(rotated) * left_jacobian_so3(w))
                                        : Eigen::Matrix3d(-skew(rotated));
    j.leftCols<3>() = d_proj * d_rot;
    j.rightCols<3>() = d_proj;
  }
  if (jacobians[1]) {
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> j(jacobians[1]);
    j = d_proj * R;
  }
  return true;
}

PoseCost::PoseCost(const StereoCamera& camera, const Observation& obs, const Eigen::Vector3d& point)
    : camera_(camera), obs_(obs), point_(point) {
  set_num_residuals(obs.stereo() ? 3 : 2);
  mutable_parameter_block_sizes()->assign({7});
}

bool PoseCost::Evaluate(double const* const* parameters, double* residuals,
                        double** jacobians) const {
  return evaluate(camera_, obs_, parameters[0], point_, residuals,
                  jacobians ? jacobians[0] : nullptr, nullptr);
}

double squared_error(const StereoCamera& camera, const Observation& obs,
                     const Eigen::Isometry3d& Tcw, const Eigen::Vector3d& point) {
  const Eigen::Vector3d pc = Tcw * point;
  if (pc.z() <= 0.0) return 1e12;
  const Eigen::Vector2d uv = camera.project(pc);
  double e = (uv - Eigen::Vector2d(obs.u, obs.v)).squaredNorm();
  if (obs.stereo()) {
    const double dr = camera.project_right(pc) - obs.ur;
    e += dr * dr;
  }
  return e * obs.inv_sigma * obs.inv_sigma;
}

ceres::LossFunction* make_robust_loss(const std::string& kind, double chi2) {
  const double width = std::sqrt(chi2);
  if (kind == "cauchy") return new ceres::CauchyLoss(width);
  return new ceres::HuberLoss(width);
}

}  // namespace slamtune::vo
