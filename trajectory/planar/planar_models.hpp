#pragma once
// Planar Kalman models of a land vehicle (kinematic models in a horizontal
// frame: x east, y north [m]; heading phi counter-clockwise from east [rad], yaw rate
// dphi/dt [rad/s], positive turning left = the "up" axis; phi is kept unwrapped).
//
// Each model is x_{k+1} = f(x_k, dt, u) + w_k with
//   T = df/dx        transition matrix (exact for the linear model, the EKF Jacobian otherwise),
//   S = int_0^dt Phi(s) G ds
//                    disturbance matrix: how a disturbance u_w held constant over the step enters the
//                    state (the discrete form x_{k+1} = T x_k + S w_k, e.g. S = [dt^2/2; dt] for the
//                    constant-velocity model),
//   Q = int_0^dt Phi(s) G Q_c G^T Phi(s)^T ds
//                    process noise of continuous white disturbances with spectral density Q_c
//                    (Van Loan 1978, "Computing integrals involving the matrix exponential", IEEE TAC
//                    23:395; Bar-Shalom, Li & Kirubarajan 2001, sec. 6.2), evaluated by 3-point
//                    Gauss-Legendre with Phi(s) = T(x_k, s): exact for the constant-velocity model
//                    (polynomial integrand of degree 2), O(dt^4 omega^2) for the turning ones,
//   plus, for a model driven by a measured turn rate u, J_u sigma_u^2 J_u^T (J_u = df/du).
//
// Models:
//   straight_line:       (x, y, vx, vy); constant velocity in the vehicle frame, white acceleration
//                        noise. The gyro, when present, is a known input that turns the velocity
//                        (u = yaw rate; u = 0: the textbook straight line). Linear in the state:
//                        T = [I A(u dt); 0 R(u dt)], A = int_0^dt R(u s) ds.
//   circle_drive:        (x, y, phi, v, omega); constant speed and turn rate, integrated exactly along
//                        the arc (x += v/omega (sin(phi + omega dt) - sin phi), ...), small random walks
//                        on v and omega. Non-linear: EKF.
//   standard_kinematic:  (x, y, phi, v, omega); the kinematic (bicycle) model x += v dt cos(phi +
//                        omega dt/2) (mid-point heading), v and omega random walks driven by white
//                        acceleration and yaw acceleration. Non-linear: EKF.
// Measurements (all models; Jacobians analytic, checked numerically in tests):
//   Position: GNSS x, y of an antenna at lever arm (forward, left) in the vehicle frame:
//             h = p + R(phi) l  (non-linear in phi when l != 0; straight_line: phi = atan2(vy, vx));
//   Speed:    odometer speed, h = v (straight_line: |v|, non-linear);
//   YawRate:  gyro yaw rate (bias removed by the caller), h = omega (straight_line: input, not a
//             measurement).

#include <Eigen/Core>

#include <memory>
#include <string>
#include <string_view>

namespace georeg::trajectory {

enum class PlanarModelKind { StraightLine, CircleDrive, StandardKinematic };
enum class PlanarMeasurementKind { Position, Speed, YawRate };

/// "straight_line", "circle_drive", "standard_kinematic" (parse throws std::invalid_argument).
const char* to_string(PlanarModelKind kind);
PlanarModelKind parse_planar_model(std::string_view name);

/// Noise of the model's continuous white disturbances.
struct PlanarProcessNoise {
  double accel_psd = 0.5;      ///< along-track (straight_line: each axis) acceleration [m^2/s^3]
  double yaw_accel_psd = 1e-3; ///< yaw acceleration [rad^2/s^3] (circle_drive, standard_kinematic)
  /// Throws std::invalid_argument naming the field when negative or not finite.
  void validate() const;
};

/// One discretised step.
struct PlanarTransition {
  Eigen::VectorXd x;  ///< f(x_k, dt, u)
  Eigen::MatrixXd T;  ///< df/dx
  Eigen::MatrixXd S;  ///< disturbance matrix (see header comment)
  Eigen::MatrixXd Q;  ///< process noise covariance
};

struct PlanarPrediction {
  Eigen::VectorXd h;  ///< predicted measurement
  Eigen::MatrixXd H;  ///< dh/dx
};

class PlanarModel {
 public:
  virtual ~PlanarModel() = default;
  virtual PlanarModelKind kind() const = 0;
  virtual Eigen::Index dim() const = 0;
  /// True when T does not depend on the state (Kalman filter proper, no linearisation).
  virtual bool linear_transition() const = 0;
  /// True when a gyro yaw rate drives the transition (input) rather than being measured.
  virtual bool yaw_rate_is_input() const = 0;

  /// f(x, dt, u) and df/dx; u the turn-rate input [rad/s] (ignored unless yaw_rate_is_input()).
  virtual Eigen::VectorXd propagate(const Eigen::VectorXd& x, double dt, double u) const = 0;
  virtual Eigen::MatrixXd jacobian(const Eigen::VectorXd& x, double dt, double u) const = 0;
  /// df/du (zero vector unless yaw_rate_is_input()).
  virtual Eigen::VectorXd input_jacobian(const Eigen::VectorXd& x, double dt, double u) const = 0;
  /// G: continuous disturbances -> state derivative; Q_c their spectral densities (diagonal).
  virtual Eigen::MatrixXd noise_map() const = 0;
  virtual Eigen::VectorXd noise_psd() const = 0;

  virtual PlanarPrediction measure(PlanarMeasurementKind kind, const Eigen::VectorXd& x,
                                   const Eigen::Vector2d& lever_arm_fl) const = 0;

  virtual Eigen::Vector2d position(const Eigen::VectorXd& x) const = 0;
  virtual double heading(const Eigen::VectorXd& x) const = 0;
  virtual double speed(const Eigen::VectorXd& x) const = 0;
  /// State from position, heading [rad, ccw from east], speed and yaw rate.
  virtual Eigen::VectorXd make_state(const Eigen::Vector2d& p, double heading, double speed,
                                     double yaw_rate) const = 0;

  /// T, S and Q for a step of dt >= 0 from x with input u (error sigma_u [rad/s], held over the step).
  PlanarTransition discretise(const Eigen::VectorXd& x, double dt, double u = 0.0, double sigma_u = 0.0) const;
};

/// Throws std::invalid_argument for invalid noise.
std::unique_ptr<PlanarModel> make_planar_model(PlanarModelKind kind, const PlanarProcessNoise& noise);

}  // namespace georeg::trajectory
