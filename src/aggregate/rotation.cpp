// src/aggregate/rotation.cpp — Euler's equations and the principal axes (Perrine (2011)
// eqs. (2.3), (2.4)) with GSL's adaptive Runge-Kutta, and the frame turn of §2.3.3.
#include "ringpatch/aggregate/rotation.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <Eigen/SVD>
#include <cmath>

#include "ringpatch/core/error.hpp"

namespace ringpatch::aggregate {
namespace {

// What the right-hand side needs. The state is scaled to be dimensionless: time u = t / T in
// [0, 1], y[0..2] = T * spin (the rotation angle rate per interval), y[3..11] = Lambda (row-major).
struct Problem {
  Vec3 moments;
  Vec3 torque_space;
  double length;
  std::uint64_t* evaluations;
};

int rhs(double, const double y[], double dydu[], void* context) {
  auto& p = *static_cast<Problem*>(context);
  ++*p.evaluations;
  const double T = p.length;
  const double w1 = y[0], w2 = y[1], w3 = y[2];  // T * spin, body axes
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> lambda(y + 3);
  // The torque is fixed in space axes: its body components follow the current axes.
  const Vec3 torque = lambda.transpose() * p.torque_space;
  const double I1 = p.moments[0], I2 = p.moments[1], I3 = p.moments[2];
  // Perrine (2011) eq. (2.3), times T^2: I1 w1' = w2 w3 (I2 - I3) + T^2 N1, etc.
  dydu[0] = (w2 * w3 * (I2 - I3) + T * T * torque[0]) / I1;
  dydu[1] = (w3 * w1 * (I3 - I1) + T * T * torque[1]) / I2;
  dydu[2] = (w1 * w2 * (I1 - I2) + T * T * torque[2]) / I3;
  // Perrine (2011) eq. (2.4): p1' = w3 p2 - w2 p3, p2' = w1 p3 - w3 p1, p3' = w2 p1 - w1 p2 for
  // the columns p_i of Lambda, i.e. Lambda' = Lambda [w]x.
  for (int r = 0; r < 3; ++r) {
    const double p1 = lambda(r, 0), p2 = lambda(r, 1), p3 = lambda(r, 2);
    dydu[3 + 3 * r + 0] = w3 * p2 - w2 * p3;
    dydu[3 + 3 * r + 1] = w1 * p3 - w3 * p1;
    dydu[3 + 3 * r + 2] = w2 * p1 - w1 * p2;
  }
  return GSL_SUCCESS;
}

// The nearest rotation (polar decomposition by SVD).
Mat3 nearest_rotation(const Mat3& m) {
  const Eigen::JacobiSVD<Mat3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {
    Mat3 u = svd.matrixU();
    u.col(2) *= -1;
    r = u * svd.matrixV().transpose();
  }
  return r;
}

}  // namespace

struct RotationIntegrator::Gsl {
  gsl_odeiv2_step* step = nullptr;
  gsl_odeiv2_control* control = nullptr;
  gsl_odeiv2_evolve* evolve = nullptr;
  ~Gsl() {
    if (evolve) gsl_odeiv2_evolve_free(evolve);
    if (control) gsl_odeiv2_control_free(control);
    if (step) gsl_odeiv2_step_free(step);
  }
};

RotationIntegrator::RotationIntegrator(double tolerance)
    : tolerance_(tolerance), gsl_(std::make_unique<Gsl>()) {
  gsl_->step = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rkck, 12);
  gsl_->control = gsl_odeiv2_control_y_new(tolerance, tolerance);
  gsl_->evolve = gsl_odeiv2_evolve_alloc(12);
}

RotationIntegrator::~RotationIntegrator() = default;

void RotationIntegrator::advance(RigidBody& body, double duration, const Vec3& torque,
                                 double frame_rate) {
  if (duration <= 0) return;
  Problem problem{body.moments, torque, duration, &evaluations_};
  gsl_odeiv2_system system{rhs, nullptr, 12, &problem};
  double y[12];
  for (int k = 0; k < 3; ++k) y[k] = duration * body.spin[k];
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(y + 3) = body.orientation;
  gsl_odeiv2_step_reset(gsl_->step);
  gsl_odeiv2_evolve_reset(gsl_->evolve);
  double u = 0, h = 1.0;  // one interval in one step when the rotation is gentle
  while (u < 1.0) {
    const int status =
        gsl_odeiv2_evolve_apply(gsl_->evolve, gsl_->control, gsl_->step, &system, &u, 1.0, &h, y);
    if (status != GSL_SUCCESS)
      throw Error(ExitCode::internal,
                  std::string("aggregate rotation: GSL odeiv2 failed: ") + gsl_strerror(status));
  }
  for (int k = 0; k < 3; ++k) body.spin[k] = y[k] / duration;
  body.orientation =
      nearest_rotation(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(y + 3));
  turn_frame(body, frame_rate * duration);
}

void turn_frame(RigidBody& body, double angle) {
  if (angle == 0) return;
  // Perrine (2011) §2.3.3: after the Euler equations, Lambda is rotated by -Omega dt.
  const double c = std::cos(angle), s = std::sin(angle);
  Mat3 turn;
  turn << c, s, 0, -s, c, 0, 0, 0, 1;  // R_z(-angle)
  body.orientation = turn * body.orientation;
}

}  // namespace ringpatch::aggregate
