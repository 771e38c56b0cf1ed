#include "trajectory/planar/planar_filter.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace georeg::trajectory {

void PlanarFilterOptions::validate() const {
  if (!(yaw_rate_input_sigma >= 0.0)) throw std::invalid_argument("yaw_rate_input_sigma must be >= 0");
  if (max_inflation_rounds < 0) throw std::invalid_argument("max_inflation_rounds must be >= 0");
  if (!(max_inflation >= 1.0)) throw std::invalid_argument("max_inflation must be >= 1");
  if (!gnss_lever_arm_fl.allFinite()) throw std::invalid_argument("gnss_lever_arm_fl must be finite");
}

PlanarFilter::PlanarFilter(std::unique_ptr<PlanarModel> model, const PlanarFilterOptions& options)
    : model_(std::move(model)), options_(options) {
  if (!model_) throw std::invalid_argument("PlanarFilter: no model");
  options_.validate();
}

void PlanarFilter::initialise(double t0, const Eigen::VectorXd& x0, const Eigen::MatrixXd& P0) {
  const Eigen::Index m = model_->dim();
  if (x0.size() != m || P0.rows() != m || P0.cols() != m) {
    throw std::invalid_argument(std::string("PlanarFilter::initialise: ") + to_string(model_->kind()) + " needs a state of " +
                                std::to_string(m) + " and a " + std::to_string(m) + " x " + std::to_string(m) + " covariance");
  }
  if (Eigen::LLT<Eigen::MatrixXd>(P0).info() != Eigen::Success || !x0.allFinite()) {
    throw std::invalid_argument("PlanarFilter::initialise: P0 is not positive definite or x0 is not finite");
  }
  epochs_.clear();
  PlanarEpoch e;
  e.t_s = t0;
  e.input_only = true;
  e.x = e.x_predicted = x0;
  e.P = e.P_predicted = P0;
  e.T = Eigen::MatrixXd::Identity(m, m);
  epochs_.push_back(std::move(e));
  turn_input_ = 0.0;
  have_turn_input_ = false;
}

const PlanarEpoch& PlanarFilter::process(const PlanarObservation& obs) {
  if (epochs_.empty()) throw std::invalid_argument("PlanarFilter::process: initialise first");
  const PlanarEpoch& prev = epochs_.back();
  const double dt = obs.t_s - prev.t_s;
  if (!(dt >= 0.0)) {
    throw std::invalid_argument("PlanarFilter::process: observation at t = " + std::to_string(obs.t_s) +
                                " s is before the current epoch t = " + std::to_string(prev.t_s) + " s");
  }
  const Eigen::Index n = obs.kind == PlanarMeasurementKind::Position ? 2 : 1;
  if (obs.z.size() != n || obs.R.rows() != n || obs.R.cols() != n) {
    throw std::invalid_argument("PlanarFilter::process: observation at t = " + std::to_string(obs.t_s) + " s needs z of " +
                                std::to_string(n) + " and R of " + std::to_string(n) + " x " + std::to_string(n));
  }
  const double sigma_u = have_turn_input_ ? options_.yaw_rate_input_sigma : 0.0;
  const PlanarTransition tr = model_->discretise(prev.x, dt, turn_input_, sigma_u);
  const Eigen::MatrixXd TPT = tr.T * prev.P * tr.T.transpose();

  PlanarEpoch e;
  e.t_s = obs.t_s;
  e.kind = obs.kind;
  e.T = tr.T;
  e.x_predicted = tr.x;
  e.P_predicted = TPT + tr.Q;
  if (obs.kind == PlanarMeasurementKind::YawRate && model_->yaw_rate_is_input()) {
    e.input_only = true;
    e.x = e.x_predicted;
    e.P = e.P_predicted;
    turn_input_ = obs.z(0);
    have_turn_input_ = true;
    epochs_.push_back(std::move(e));
    return epochs_.back();
  }

  const PlanarPrediction pred = model_->measure(obs.kind, tr.x, options_.gnss_lever_arm_fl);
  const Eigen::VectorXd d = obs.z - pred.h;
  TestLevels levels = options_.levels;
  if (levels.max_exclusions == 0) levels.max_exclusions = static_cast<std::size_t>(n);
  auto update = [&](double lambda) {
    e.x = tr.x;
    e.P = TPT + lambda * tr.Q;
    e.P_predicted = e.P;
    return tested_update(e.x, e.P, d, pred.H, obs.R, levels);
  };
  e.first_test = e.test = update(1.0);
  // System-model test (header comment): a failure no single observation explains inflates Q.
  if (options_.inflate_process_noise && dt > 0.0 && !e.test.global_passed && e.test.num_excluded == 0) {
    double lambda = 1.0;
    for (int round = 0; round < options_.max_inflation_rounds && !e.test.global_passed; ++round) {
      lambda = std::min(options_.max_inflation, lambda * e.test.global_statistic / e.test.global_critical);
      e.test = update(lambda);
      if (lambda >= options_.max_inflation) break;
    }
    e.q_inflation = lambda;
  }
  epochs_.push_back(std::move(e));
  return epochs_.back();
}

void PlanarFilter::process_all(std::vector<PlanarObservation> observations) {
  std::stable_sort(observations.begin(), observations.end(),
                   [](const PlanarObservation& a, const PlanarObservation& b) { return a.t_s < b.t_s; });
  for (const PlanarObservation& o : observations) process(o);
}

RtsResult PlanarFilter::smooth() const {
  std::vector<RtsEpoch> in(epochs_.size());
  for (std::size_t k = 0; k < epochs_.size(); ++k) {
    in[k].x_filtered = epochs_[k].x;
    in[k].P_filtered = epochs_[k].P;
    if (k + 1 < epochs_.size()) {
      in[k].T_next = epochs_[k + 1].T;
      in[k].x_predicted_next = epochs_[k + 1].x_predicted;
      in[k].P_predicted_next = epochs_[k + 1].P_predicted;
    } else {
      in[k].T_next = Eigen::MatrixXd::Identity(model_->dim(), model_->dim());
      in[k].x_predicted_next = epochs_[k].x;
      in[k].P_predicted_next = epochs_[k].P;
    }
  }
  return rts_smooth(in);
}

}  // namespace georeg::trajectory
