#pragma once
/// \file alignment.hpp
/// North on a base that moves: inertial-frame (optimisation-based) alignment and a quasi-static
/// error-state Kalman filter with a Rauch–Tung–Striebel smoother, beside the static solver of
/// strapdown.hpp, behind one entry point (docs/alignment.md).
///
/// Frames (frames.hpp; strapdown.hpp): n = NED at the site (Earth-fixed), b = FRD body; n0 and b0 are
/// n and b at the first sample frozen in inertial space. Then (Wu et al. 2011; Silson 2011)
///   n_R_b(t) = n_R_n0(t) * n0_R_b0 * b0_R_b(t),
/// n0_R_n(t) = exp([w_ie_n x] t) (the Earth's turn, exact), b0_R_b(t) from the gyro increments with
/// the previous-sample coning correction phi = dtheta + dtheta_prev x dtheta / 12 (Savage 1998),
/// and n0_R_b0 constant. Integrating v' = f + g in n0:
///   beta(t)  = int_0^t b0_R_b f_b dt       (increments with the rotation and sculling terms
///              dv + dtheta x dv / 2 + (dtheta_prev x dv + dv_prev x dtheta) / 12, Savage 1998),
///   alpha(t) = int_0^t n0_R_n (0, 0, -g) dt (closed form),
///   alpha(t) = n0_R_b0 beta(t) + u(t),      u = the base's own velocity change (~0 at rest).
/// - inertial: n0_R_b0 = argmin sum_k |alpha_k - C beta_k|^2 over the epochs t_k (Wahba's problem,
///   solved by SVD, Markley 1988); its 1 sigma is the exact linearised response of that fit to white
///   and constant gyro and accelerometer errors and to the velocity noise of u (docs, "sigma").
/// - kalman: with the inertial attitude as nominal, a 12-state error-state filter in n0 (attitude
///   error, velocity error, gyro bias, accelerometer bias; Groves 2013 Sec. 14.2 in an inertial frame)
///   with u = 0 as the measurement at every epoch (zero-velocity update), then an RTS smoother; heading
///   1 sigma from the smoothed covariance; a normalised-innovation-squared (NIS) test that inflates the
///   sigma by sqrt(NIS / dof) and names the time spans where the model is rejected.
/// - static: the existing StrapdownSolver (level from the mean specific force, heading from the mean
///   rate), unchanged.
/// Memory: the epochs are decimated (update_interval_s, default 1 s); per epoch the solver keeps
/// 26 doubles of pre-integrated increments and, for the smoother, the predicted and filtered state and
/// covariance (2 x (12 + 144) doubles): about 2.7 KB per epoch, i.e. per second of record at 1 Hz,
/// whatever the sample rate. Valid for |latitude| < 89.9 deg (the heading sigma grows as sec L),
/// |pitch| < 80 deg, a quasi-static base (rms velocity << 1 m/s about a fixed point).

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "meridian/io/imu_record.hpp"
#include "meridian/io/log.hpp"
#include "meridian/solve/solve.hpp"
#include "meridian/solve/strapdown.hpp"

namespace meridian::inline solve {

/// automatic: decided from the record (docs/alignment.md "The default: auto"): the static solver
/// where every channel's 1-s block means scatter as white noise and no motion or disturbance is
/// flagged, else the Kalman filter and smoother.
enum class AlignmentMethod { static_base, inertial, kalman, automatic };
/// "static", "inertial", "kalman", "auto"; throws meridian::Error on anything else.
AlignmentMethod parse_alignment_method(std::string_view name);
const char* alignment_method_name(AlignmentMethod m);

struct AlignmentOptions {
  AlignmentMethod method = AlignmentMethod::automatic;
  double update_interval_s = 1.0;    ///< decimated epochs: fit epochs and Kalman updates
  double heading_interval_s = 1.0;   ///< heading history spacing (a multiple of update_interval_s)
  double min_duration_s = 60.0;      ///< shorter records are an error
  double velocity_sigma_m_s = 0.0;   ///< 1 sigma of the base velocity about rest; 0: from the data
  double velocity_floor_m_s = 1e-4;  ///< lower bound of the data-derived velocity sigma
  double initial_attitude_sigma_rad = 0.0174532925199433;  ///< Kalman prior about the inertial fit (1 deg)
  double motion_window_s = 10.0;                           ///< base-motion test window
  double motion_velocity_m_s = 0.05;   ///< velocity change over a window that means "the base moved"
  double motion_displacement_m = 0.1;  ///< displacement over a window that means "the base moved"
  double nis_window_s = 60.0;          ///< NIS test window
  double stuck_run_s = 1.0;            ///< identical consecutive values for this long: a stuck or saturated channel
  double rate_tolerance = 0.05;        ///< allowed relative change of the sample interval
  /// auto: a channel whose block means (update_interval_s) scatter more than this many times the
  /// white-noise level of its sample-to-sample differences (or beyond the chi-square 0.999 quantile)
  /// shows base motion.
  double still_ratio_bound = 2.0;
  /// Sigma from the data: the record is cut into this many sub-windows at most (at least 6, each at
  /// least 10 update intervals; fewer than 6 is an error), fitted alone (docs "sigma from the data").
  int max_subwindows = 20;
  double subwindow_target_s = 30.0;  ///< preferred sub-window length (s)
  double target_sigma_rad = 0.0;     ///< > 0: report when the forward sigma first reached it
};

/// Heading of the forward axis against time (t from the log's time origin, s): the smoothed
/// history (every sample of the record informs each point) and, where the estimator has one, the
/// forward history (only the samples up to t: what a north finder shows while it runs; the Kalman
/// filter before smoothing, or the static solver's running means), on the same times.
struct HeadingHistory {
  double interval_s = 0;
  std::vector<double> t_s, heading_rad, heading_sigma_rad;
  std::vector<double> forward_heading_rad, forward_sigma_rad;  ///< empty: none
  double target_sigma_rad = 0;                                 ///< asked for (0: none)
  std::optional<double> time_to_target_s;  ///< first t (from the record's start) with forward sigma <= target
};

struct AlignmentSolution {
  AzimuthSolution azimuth;  ///< azimuth at epoch_s (the record's middle epoch), sigma, warnings, spans
  HeadingHistory heading;
  AlignmentMethod method = AlignmentMethod::static_base;
  Mat3 n0_R_b0 = Mat3::Identity();  ///< initial attitude (inertial and kalman)
  double velocity_sigma_m_s = 0;    ///< used for u (inertial sigma, Kalman R)
  double nis_mean = 0;              ///< kalman: sum NIS / (3 N)
  double sigma_inflation = 1;       ///< applied to the stated sigma (NIS or motion test)
  bool model_rejected = false, base_moved = false;
  double still_ratio = 0;        ///< largest block-mean scatter over the white-noise level (all channels)
  std::size_t stored_bytes = 0;  ///< decimated store held for the fit and the smoother
};

/// Streaming alignment: feed samples in time order (rates in the declared axes, as LogReader gives
/// them), then finish(). Checks (meridian::Error naming the time and line): a changing sample
/// interval, a record shorter than min_duration_s, a channel constant over the whole record, a
/// specific force off gravity by > 5 %, gyros that do not see the Earth rate (ratio outside 0.5..2).
namespace alignment_detail {
struct Epoch;  ///< one decimated epoch (internal to the solve module: src/solve/detail/alignment_detail.hpp)
}

class AlignmentSolver {
 public:
  AlignmentSolver(StrapdownConfig config, AlignmentOptions options, std::string source);
  ~AlignmentSolver();
  void add(const LogSample& s);
  /// Increments in FRD over [t_end - dt, t_end] (the in-memory path).
  void add_increments(double t_end_s, double dt_s, const Vec3& dtheta_frd, const Vec3& dv_frd, long line);
  AlignmentSolution finish(long rows_read, long last_line);
  /// For the live forward filter (online.hpp), which reads the epochs as they are made: the
  /// decimated epochs so far (epoch 0 at the start), the mean squared second difference of the
  /// increments per channel (FRD gyro x y z, accelerometer x y z; 6 sigma^2 for white noise) and
  /// the sample interval (0 before the first sample).
  const std::vector<alignment_detail::Epoch>& epochs() const;
  std::array<double, 6> mean_second_differences() const;
  double sample_interval_s() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The library entry: the same inputs as solve_strapdown plus the method.
AlignmentSolution solve_alignment(LogReader& reader, const StrapdownConfig& config, const AlignmentOptions& options);
/// In memory (simulated records, benchmarks): every method.
AlignmentSolution align_record(const ImuRecord& record, const StrapdownConfig& config, const AlignmentOptions& options);

}  // namespace meridian::inline solve
