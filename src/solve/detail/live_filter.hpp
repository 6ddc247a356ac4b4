#pragma once
// Internal to the solve module: the causal forward filter behind the live estimate of the strapdown
// inertial, kalman and auto methods (solve/online.hpp; docs/live-api.md). It reads the epochs the
// AlignmentSolver makes as they are made, and runs the batch filter's step (kalman_step) once per
// epoch: constant work per epoch, no allocation after the warm-up.
#include <array>
#include <cstddef>
#include <vector>

#include "meridian/solve/alignment.hpp"
#include "solve/detail/alignment_detail.hpp"

namespace meridian::inline solve::alignment_detail {

class LiveFilter {
 public:
  LiveFilter(const StrapdownConfig& config, const AlignmentOptions& options);
  /// Runs over the epochs not yet seen (the first call after the warm-up runs the warm-up epochs
  /// too). d2_mean: the increments' mean squared second differences (AlignmentSolver), dt the
  /// sample interval.
  void advance(const std::vector<Epoch>& epochs, const std::array<double, 6>& d2_mean, double dt);
  /// After the warm-up, and, where the attitude prior was capped at 30 deg (the warm-up fit's error
  /// may then exceed it: the gyro bias near the horizontal Earth rate), once the data have brought
  /// the heading sigma below 0.75 of the prior: before that the estimate is the prior's, not the data's.
  bool ready() const { return started_ && (!prior_capped_ || sigma_rad() <= 0.75 * km_.sigma_att0); }
  /// After the warm-up: the forward axis' heading at the last epoch and its 1 sigma from the
  /// filter's covariance; disturbed when the NIS over the last nis_window_s rejects the model.
  double heading_rad() const;
  double sigma_rad() const;
  bool disturbed() const;
  double t_s() const { return t_last_; }  ///< the last epoch (s from the first sample's start)
  std::size_t epochs_used() const { return next_ == 0 ? 0 : next_ - 1; }
  /// The noise levels in use (set at the end of the warm-up).
  const KalmanModel& model() const { return km_; }

 private:
  void start(const std::vector<Epoch>& epochs, const std::array<double, 6>& d2_mean, double dt);
  void step(const Epoch& prev, const Epoch& cur);
  void run_from_start(const std::vector<Epoch>& epochs, std::size_t last);
  void relinearise_if_needed(const std::vector<Epoch>& epochs);
  static constexpr int kMaxRelinearisations = 32;
  int relinearisations_ = 0;
  bool prior_capped_ = false;

  StrapdownConfig cfg_;
  AlignmentOptions opt_;
  Vec3 w_ie_ = Vec3::Zero();
  double warmup_s_ = 60;
  std::size_t next_ = 1;  // the next epoch to read
  bool started_ = false;
  Mat3 B_ = Mat3::Zero(), C0_ = Mat3::Identity();
  KalmanModel km_;
  Mat12 Qc_ = Mat12::Zero();
  Mat3 R_ = Mat3::Zero();
  Vec12 x_ = Vec12::Zero(), xp_ = Vec12::Zero(), xf_ = Vec12::Zero();
  Mat12 P_ = Mat12::Zero(), Pp_ = Mat12::Zero(), Pf_ = Mat12::Zero();
  Eigen::Quaterniond q_last_ = Eigen::Quaterniond::Identity();
  double t_last_ = 0;
  // NIS of the last nis_window_s: a ring of per-epoch values and their running sum.
  std::vector<double> nis_ring_;
  std::size_t nis_pos_ = 0, nis_count_ = 0;
  double nis_sum_ = 0, nis_bound_ = 0;
};

}  // namespace meridian::inline solve::alignment_detail
