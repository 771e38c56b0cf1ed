#include "trajectory/planar/planar_models.hpp"

#include "core/enum_names.hpp"

#include <cmath>
#include <stdexcept>

namespace georeg::trajectory {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// f1 = sin(t)/t, f2 = (1 - cos t)/t and their derivatives, with Taylor series near t = 0 where the
/// closed forms cancel: the chord of an arc of turn angle t is dt * v * (f1, f2) in the start frame.
struct ArcFactors {
  double f1, f2, df1, df2;
  explicit ArcFactors(double t) {
    if (std::abs(t) < 1e-4) {
      const double t2 = t * t;
      f1 = 1.0 - t2 / 6.0;
      f2 = t / 2.0 - t * t2 / 24.0;
      df1 = -t / 3.0;
      df2 = 0.5 - t2 / 8.0;
    } else {
      const double s = std::sin(t), c = std::cos(t);
      f1 = s / t;
      f2 = (1.0 - c) / t;
      df1 = (t * c - s) / (t * t);
      df2 = (t * s - (1.0 - c)) / (t * t);
    }
  }
};

Eigen::Matrix2d rot(double a) {
  Eigen::Matrix2d R;
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return R;
}
const Eigen::Matrix2d kJ = (Eigen::Matrix2d() << 0.0, -1.0, 1.0, 0.0).finished();  // +90 deg: d R(a)/da = J R(a)

void check_state(const VectorXd& x, Eigen::Index dim, const char* model) {
  if (x.size() != dim) {
    throw std::invalid_argument(std::string(model) + ": state has " + std::to_string(x.size()) +
                                " elements, expected " + std::to_string(dim));
  }
}

// ---- straight line: (x, y, vx, vy), the velocity turned by the gyro input u -------------------
class StraightLine final : public PlanarModel {
 public:
  explicit StraightLine(const PlanarProcessNoise& n) : noise_(n) {}
  PlanarModelKind kind() const override { return PlanarModelKind::StraightLine; }
  Eigen::Index dim() const override { return 4; }
  bool linear_transition() const override { return true; }
  bool yaw_rate_is_input() const override { return true; }

  VectorXd propagate(const VectorXd& x, double dt, double u) const override {
    check_state(x, 4, "straight_line");
    return jacobian(x, dt, u) * x;  // linear: f(x) = T x
  }
  MatrixXd jacobian(const VectorXd&, double dt, double u) const override {
    const ArcFactors a(u * dt);
    MatrixXd T = MatrixXd::Identity(4, 4);
    T.block<2, 2>(0, 2) << dt * a.f1, -dt * a.f2, dt * a.f2, dt * a.f1;  // A = int_0^dt R(u s) ds
    T.block<2, 2>(2, 2) = rot(u * dt);
    return T;
  }
  VectorXd input_jacobian(const VectorXd& x, double dt, double u) const override {
    const ArcFactors a(u * dt);
    const Eigen::Vector2d v = x.segment<2>(2);
    Eigen::Matrix2d dA;
    dA << a.df1, -a.df2, a.df2, a.df1;
    VectorXd J(4);
    J.head<2>() = dt * dt * dA * v;
    J.tail<2>() = dt * kJ * rot(u * dt) * v;
    return J;
  }
  MatrixXd noise_map() const override {
    MatrixXd G = MatrixXd::Zero(4, 2);
    G.block<2, 2>(2, 0).setIdentity();
    return G;
  }
  VectorXd noise_psd() const override { return Eigen::Vector2d::Constant(noise_.accel_psd); }

  PlanarPrediction measure(PlanarMeasurementKind kind, const VectorXd& x, const Eigen::Vector2d& l) const override {
    check_state(x, 4, "straight_line");
    const Eigen::Vector2d v = x.segment<2>(2);
    const double speed = v.norm();
    // Direction of travel; undefined at rest, where the lever arm and speed Jacobian are dropped.
    const bool moving = speed > 1e-3;
    const Eigen::Vector2d e = moving ? Eigen::Vector2d(v / speed) : Eigen::Vector2d(1.0, 0.0);
    const Eigen::Matrix2d de_dv = moving ? Eigen::Matrix2d((Eigen::Matrix2d::Identity() - e * e.transpose()) / speed)
                                         : Eigen::Matrix2d::Zero();
    PlanarPrediction p;
    switch (kind) {
      case PlanarMeasurementKind::Position: {
        const Eigen::Matrix2d L = l.x() * Eigen::Matrix2d::Identity() + l.y() * kJ;  // R(phi) l = L e
        p.h = x.head<2>() + (moving ? Eigen::Vector2d(L * e) : Eigen::Vector2d::Zero());
        p.H = MatrixXd::Zero(2, 4);
        p.H.block<2, 2>(0, 0).setIdentity();
        p.H.block<2, 2>(0, 2) = L * de_dv;
        return p;
      }
      case PlanarMeasurementKind::Speed:
        p.h = VectorXd::Constant(1, speed);
        p.H = MatrixXd::Zero(1, 4);
        if (moving) p.H.block<1, 2>(0, 2) = e.transpose();
        return p;
      case PlanarMeasurementKind::YawRate:
        break;
    }
    throw std::invalid_argument("straight_line: the yaw rate is an input of this model, not a measurement");
  }

  Eigen::Vector2d position(const VectorXd& x) const override { return x.head<2>(); }
  double heading(const VectorXd& x) const override { return std::atan2(x(3), x(2)); }
  double speed(const VectorXd& x) const override { return x.segment<2>(2).norm(); }
  VectorXd make_state(const Eigen::Vector2d& p, double phi, double v, double) const override {
    VectorXd x(4);
    x << p, v * std::cos(phi), v * std::sin(phi);
    return x;
  }

 private:
  PlanarProcessNoise noise_;
};

// ---- heading models: (x, y, phi, v, omega); circle drive (exact arc) and standard kinematic
// (mid-point heading) differ only in how the chord of one step is integrated ---------------------
class HeadingSpeedYawRate final : public PlanarModel {
 public:
  HeadingSpeedYawRate(PlanarModelKind kind, const PlanarProcessNoise& n) : kind_(kind), noise_(n) {}
  PlanarModelKind kind() const override { return kind_; }
  Eigen::Index dim() const override { return 5; }
  bool linear_transition() const override { return false; }
  bool yaw_rate_is_input() const override { return false; }

  /// Chord of one step in the world frame, and its derivative with respect to omega.
  void chord(const VectorXd& x, double dt, Eigen::Vector2d& d, Eigen::Vector2d& dd_domega) const {
    const double phi = x(2), v = x(3), t = x(4) * dt;
    if (kind_ == PlanarModelKind::CircleDrive) {
      // Exact arc of constant v and omega: chord = v dt R(phi) (f1, f2).
      const ArcFactors a(t);
      d = v * dt * rot(phi) * Eigen::Vector2d(a.f1, a.f2);
      dd_domega = v * dt * dt * rot(phi) * Eigen::Vector2d(a.df1, a.df2);
    } else {
      // The kinematic model: chord = v dt (cos, sin)(phi + omega dt / 2), mid-point heading.
      const double psi = phi + 0.5 * t;
      d = v * dt * Eigen::Vector2d(std::cos(psi), std::sin(psi));
      dd_domega = 0.5 * dt * kJ * d;
    }
  }
  VectorXd propagate(const VectorXd& x, double dt, double) const override {
    check_state(x, 5, to_string(kind_));
    Eigen::Vector2d d, dw;
    chord(x, dt, d, dw);
    VectorXd n = x;
    n.head<2>() += d;
    n(2) += x(4) * dt;
    return n;
  }
  MatrixXd jacobian(const VectorXd& x, double dt, double) const override {
    check_state(x, 5, to_string(kind_));
    Eigen::Vector2d d, dw;
    chord(x, dt, d, dw);
    MatrixXd T = MatrixXd::Identity(5, 5);
    T.block<2, 1>(0, 2) = kJ * d;  // the chord turns with phi
    // The chord is linear in v; recompute it for v = 1 rather than divide by a speed that may be 0.
    VectorXd unit = x;
    unit(3) = 1.0;
    Eigen::Vector2d d1, dw1;
    chord(unit, dt, d1, dw1);
    T.block<2, 1>(0, 3) = d1;
    T.block<2, 1>(0, 4) = dw;
    T(2, 4) = dt;
    return T;
  }
  VectorXd input_jacobian(const VectorXd&, double, double) const override { return VectorXd::Zero(5); }
  MatrixXd noise_map() const override {
    MatrixXd G = MatrixXd::Zero(5, 2);
    G(3, 0) = 1.0;  // white acceleration -> speed random walk
    G(4, 1) = 1.0;  // white yaw acceleration -> yaw-rate random walk
    return G;
  }
  VectorXd noise_psd() const override { return Eigen::Vector2d(noise_.accel_psd, noise_.yaw_accel_psd); }

  PlanarPrediction measure(PlanarMeasurementKind kind, const VectorXd& x, const Eigen::Vector2d& l) const override {
    check_state(x, 5, to_string(kind_));
    PlanarPrediction p;
    switch (kind) {
      case PlanarMeasurementKind::Position: {
        const Eigen::Vector2d arm = rot(x(2)) * l;
        p.h = x.head<2>() + arm;
        p.H = MatrixXd::Zero(2, 5);
        p.H.block<2, 2>(0, 0).setIdentity();
        p.H.block<2, 1>(0, 2) = kJ * arm;
        return p;
      }
      case PlanarMeasurementKind::Speed:
        p.h = VectorXd::Constant(1, x(3));
        p.H = MatrixXd::Zero(1, 5);
        p.H(0, 3) = 1.0;
        return p;
      case PlanarMeasurementKind::YawRate:
        p.h = VectorXd::Constant(1, x(4));
        p.H = MatrixXd::Zero(1, 5);
        p.H(0, 4) = 1.0;
        return p;
    }
    throw std::invalid_argument("unknown measurement kind");
  }

  Eigen::Vector2d position(const VectorXd& x) const override { return x.head<2>(); }
  double heading(const VectorXd& x) const override { return x(2); }
  double speed(const VectorXd& x) const override { return x(3); }
  VectorXd make_state(const Eigen::Vector2d& p, double phi, double v, double omega) const override {
    VectorXd x(5);
    x << p, phi, v, omega;
    return x;
  }

 private:
  PlanarModelKind kind_;
  PlanarProcessNoise noise_;
};

}  // namespace

namespace {
constexpr EnumName<PlanarModelKind> kPlanarModelNames[] = {
    {PlanarModelKind::StraightLine, "straight_line"},
    {PlanarModelKind::CircleDrive, "circle_drive"},
    {PlanarModelKind::StandardKinematic, "standard_kinematic"},
};
}  // namespace

const char* to_string(PlanarModelKind value) { return enum_name(kPlanarModelNames, value); }
PlanarModelKind parse_planar_model(std::string_view name) { return parse_enum(kPlanarModelNames, name, "planar model"); }

void PlanarProcessNoise::validate() const {
  if (!(accel_psd >= 0.0) || !std::isfinite(accel_psd)) throw std::invalid_argument("accel_psd must be finite and >= 0");
  if (!(yaw_accel_psd >= 0.0) || !std::isfinite(yaw_accel_psd)) {
    throw std::invalid_argument("yaw_accel_psd must be finite and >= 0");
  }
}

PlanarTransition PlanarModel::discretise(const VectorXd& x, double dt, double u, double sigma_u) const {
  if (!(dt >= 0.0) || !std::isfinite(dt)) throw std::invalid_argument("discretise: dt must be finite and >= 0");
  PlanarTransition tr;
  tr.x = propagate(x, dt, u);
  tr.T = jacobian(x, dt, u);
  const MatrixXd G = noise_map();
  const VectorXd qc = noise_psd();
  tr.S = MatrixXd::Zero(dim(), G.cols());
  tr.Q = MatrixXd::Zero(dim(), dim());
  // 3-point Gauss-Legendre on [0, dt] of Phi(s) G (-> S) and Phi(s) G Q_c G^T Phi(s)^T (-> Q).
  static const double xi[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  static const double wt[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  for (int i = 0; i < 3; ++i) {
    const double s = 0.5 * dt * (1.0 + xi[i]), w = 0.5 * dt * wt[i];
    const MatrixXd PhiG = jacobian(x, s, u) * G;
    tr.S += w * PhiG;
    tr.Q += w * PhiG * qc.asDiagonal() * PhiG.transpose();
  }
  if (sigma_u > 0.0) {
    const VectorXd Ju = input_jacobian(x, dt, u);
    tr.Q += sigma_u * sigma_u * Ju * Ju.transpose();
  }
  tr.Q = 0.5 * (tr.Q + tr.Q.transpose());
  return tr;
}

std::unique_ptr<PlanarModel> make_planar_model(PlanarModelKind kind, const PlanarProcessNoise& noise) {
  noise.validate();
  if (kind == PlanarModelKind::StraightLine) return std::make_unique<StraightLine>(noise);
  return std::make_unique<HeadingSpeedYawRate>(kind, noise);
}

}  // namespace georeg::trajectory
