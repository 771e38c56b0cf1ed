#pragma once
// Planar (extended) Kalman filter over any PlanarModel (trajectory/planar/planar_models.hpp): predicts to
// each observation's time and updates with tested_update (global test, w-test, data snooping,
// MDB; trajectory/estimation/kalman_update.hpp). Observations of any subset of sensors arrive at their own
// rates; each one is an epoch. A gyro sample for a model driven by the yaw rate
// (yaw_rate_is_input) is an epoch without update that sets the turn input for the next steps, so
// every step has one constant input and one transition matrix (as the RTS smoother needs).
//
// System-model test: when the global test of an update fails and data snooping finds no single
// observation to blame (none excluded), the prediction of that step is doubted, not the data: the
// process noise of the step is inflated, Q <- lambda Q, and the update repeated from the same
// prediction, with lambda_{j+1} = lambda_j * T_j / chi^2_crit (T_j the global statistic of round
// j: the factor by which the innovation exceeds its expected size), until the test passes, the
// rounds run out or lambda reaches its cap. lambda is recorded per epoch (1 = not inflated).

#include "trajectory/estimation/kalman_update.hpp"
#include "trajectory/planar/planar_models.hpp"
#include "trajectory/estimation/rts_smoother.hpp"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace georeg::trajectory {

/// One observation: GNSS position (z = x, y [m]; R 2 x 2), odometer speed (z [m/s]) or gyro yaw rate
/// (z [rad/s], bias removed).
struct PlanarObservation {
  double t_s = 0.0;
  PlanarMeasurementKind kind = PlanarMeasurementKind::Position;
  Eigen::VectorXd z;
  Eigen::MatrixXd R;
};

struct PlanarFilterOptions {
  TestLevels levels;  ///< max_exclusions 0 here means: every observation of an epoch may be excluded
  Eigen::Vector2d gnss_lever_arm_fl = Eigen::Vector2d::Zero();  ///< antenna in the vehicle frame (fwd, left) [m]
  double yaw_rate_input_sigma = 0.005;  ///< [rad/s] error of a gyro sample used as input, held over a step
  bool inflate_process_noise = true;    ///< system-model test (see header comment)
  int max_inflation_rounds = 5;
  double max_inflation = 1e4;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct PlanarEpoch {
  double t_s = 0.0;
  PlanarMeasurementKind kind = PlanarMeasurementKind::Position;
  bool input_only = false;  ///< a gyro input sample: no update, test empty
  Eigen::VectorXd x, x_predicted;  ///< after / before the update
  Eigen::MatrixXd P, P_predicted;
  Eigen::MatrixXd T;               ///< transition (Jacobian) from the previous epoch to this one
  UpdateTest first_test;           ///< tested with the nominal Q
  UpdateTest test;                 ///< the test of the update applied (after any inflation)
  double q_inflation = 1.0;        ///< lambda of the system-model test
};

class PlanarFilter {
 public:
  PlanarFilter(std::unique_ptr<PlanarModel> model, const PlanarFilterOptions& options);

  /// Starts at t0 with x0 (model.dim()) and P0; throws on wrong sizes or a P0 that is not PD.
  void initialise(double t0, const Eigen::VectorXd& x0, const Eigen::MatrixXd& P0);
  /// Predicts to obs.t_s and updates; throws std::invalid_argument for an observation before the
  /// current time, a size mismatch or a measurement the model does not have.
  const PlanarEpoch& process(const PlanarObservation& obs);
  /// Every observation sorted by time (stable: equal times keep their order), then processed.
  void process_all(std::vector<PlanarObservation> observations);

  const PlanarModel& model() const { return *model_; }
  const std::vector<PlanarEpoch>& epochs() const { return epochs_; }
  /// RTS smoothing of every epoch since initialise (the initial state is epoch 0).
  RtsResult smooth() const;

 private:
  std::unique_ptr<PlanarModel> model_;
  PlanarFilterOptions options_;
  std::vector<PlanarEpoch> epochs_;
  double turn_input_ = 0.0;
  bool have_turn_input_ = false;
};

}  // namespace georeg::trajectory
