#pragma once
/// \file solve.hpp
/// Azimuth from a recorded single-axis gyro log: indexed schedules (any number of positions at any
/// triads or table angles) and continuous rotation (carouseling), streamed.
///
/// Model (per sample i, SI; docs/solve.md "Single-axis least squares"): the gyro's input axis in
/// position k, ira = (x, y, z) in the platform frame p (North-East-Down when level, azimuth A of the
/// platform x axis clockwise from North), senses (Rhoades 1972 Eqs. 1, 4; level platform)
///   w_i = Omega cos L (x cos A - y sin A) - Omega sin L z + B [+ d (t_i - t_ref)]
///         [+ k_SRA f_IRA - k_IRA f_SRA] + noise,     f_p = (0, 0, -g)
/// (written once in estimate/single_axis_model.hpp: the regressor, the design matrix, the names).
/// Writing X = Omega cos L cos A, Y = Omega cos L sin A, the model is linear in (X, Y, B, d, k):
/// the sum of squared residuals is an exact quadratic form c' M c in c = (X, Y, B, d, k.., -1), where
/// M = sum z z' of the regressor-and-data vectors z. M is accumulated while streaming (constant
/// memory; per-dwell moments for indexed schedules), and the constrained problem (X^2 + Y^2 =
/// (Omega cos L)^2, i.e. one unknown A) is solved by Gauss–Newton on that quadratic form: exact for
/// any azimuth. A schedule whose input axes are all +-E senses only sin A (the report's four
/// positions): then A is taken in (-90, 90] deg, as the report's asin inversion does.
///
/// Weighting: without a noise model, ordinary least squares over the samples (optimal for white
/// noise; 1 sigma from the residual variance). With a noise model (NoiseModel), generalised least
/// squares on the dwell means with their exact covariance C (interval_mean_covariance,
/// noise_model.hpp); its covariance
/// (J' C^-1 J)^-1 is the Cramér–Rao bound for the dwell means of this schedule (Gaussian noise,
/// linearised at the estimate). For the report's four positions the exact sigma of the report's
/// difference W = (W1 - W2 + W3 - W4)/4 under the same model is given beside it.
///
/// Valid domain: |L| < kMaxLatitudeDeg = 89.9 deg (model/earth.hpp); static platform apart from the modelled drift and tiltmeter
/// corrections; dwell means need >= 1 sample. Accuracy: the estimate is the exact minimiser of the
/// stated cost (Gauss–Newton converged to < 1e-14 rad); the four-position OLS equals the report's
/// exact inversion asin(-W/(Omega cos L)) to rounding when dwells are equal (tests).

#include <Eigen/Core>
#include <memory>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "meridian/core/frames.hpp"
#include "meridian/io/log.hpp"
#include "meridian/model/noise_model.hpp"
#include "meridian/core/units.hpp"

namespace meridian::inline solve {

/// The solved azimuth through the reduction chain (reduction.hpp): the solve gives the
/// instantaneous astronomic azimuth (relative to the meridian of the instantaneous rotation axis
/// at the plumb line); `meridian solve` fills the conventional-pole, geodetic and grid azimuths
/// when their inputs (polar motion, deflection, projection) are given.
struct SolveReductions {
  double azimuth_astronomic_instantaneous_rad = 0.0;
  std::optional<double> azimuth_astronomic_conventional_rad;
  std::optional<double> azimuth_geodetic_rad;
  std::optional<double> azimuth_grid_rad;
  /// 1 sigma of each reduced azimuth (geodesy/reduction.hpp propagate_reduction_uncertainty): the
  /// solution's sigma and the 1 sigma of every reduction input given, with their correlations.
  std::optional<double> sigma_conventional_rad, sigma_geodetic_rad, sigma_grid_rad;
  /// Instrument constant applied (A = A_gyro - E; geodesy/calibration.hpp) and the file it came from.
  std::optional<double> instrument_constant_rad;
  std::string calibration_source;
};

/// How the tiltmeter's tilt rate over a dwell is formed (docs/solve.md "Tiltmeter"):
///  - slope: the least-squares slope of the tilt samples (optimal for a tilt linear in time with a
///    noisy tiltmeter; blind to a sway or bump that returns within the dwell);
///  - integrated: the mean over the dwell's samples of each sample interval's tilt change /
///    interval, from the tilt at the interval boundaries (the mean of neighbouring samples; at a
///    dwell's ends the reflection of the inner boundary through the end sample), which is what a
///    rate-integrating gyro's dwell mean holds, ira . (eps(t_end) - eps(t_start)) / T, for any tilt
///    history (error O(dt^2 eps'') at the ends; tiltmeter noise enters as ~ sigma_tilt / T).
enum class TiltRate { slope, integrated };

struct SingleAxisConfig {
  double latitude_rad = 0.0;
  double earth_rate_rad_s = units::earth_rate;
  double gravity_m_s2 = units::g0;
  /// Indexed schedule: triad of position index j (1-based) is triads[j-1].
  std::vector<Triad> triads;
  /// Table mode (a table-angle column): the gyro triad at table angle 0, rotated about the
  /// platform's Down axis by the table angle (clockwise seen from above).
  std::optional<Triad> table_mount;
  bool carousel = false;  ///< continuous rotation: every sample its own table angle
  bool fit_drift = false;
  bool fit_g_sensitivity = false;
  /// Gyro noise model (noise_model.hpp; a scenario's [gyro.noise], or white_gauss_markov_rrw_model
  /// of data-sheet values). Each dwell is its own position (turn-on bias). Empty = none.
  std::optional<NoiseModel> noise_model;
  /// Disturbance detection: window length and threshold (in sigma of a window mean).
  bool detect_disturbance = true;
  double window_s = 10.0;
  double threshold_sigma = 5.0;
  bool exclude_disturbed = false;
  TiltRate tilt_rate = TiltRate::slope;  ///< tiltmeter tilt rate of a dwell
  /// Angle tolerance that separates table positions (rad).
  double table_angle_tolerance_rad = 1e-6;
};

struct DwellSummary {
  int index = 0;                 ///< position index (1-based), or table position number
  double table_angle_rad = 0.0;  ///< table mode
  Vec3 ira_p = Vec3::Zero();
  long n = 0;  ///< samples used
  double t_first_s = 0, t_last_s = 0, t_mean_s = 0;
  long line_first = 0, line_last = 0;
  double mean_rate_rad_s = 0;       ///< after tiltmeter corrections
  double predicted_rate_rad_s = 0;  ///< the fitted model at t_mean
  double residual_rad_s = 0;        ///< mean - predicted
  double sample_sigma_rad_s = 0;    ///< within-dwell sample std
  /// 1 sigma of residual_rad_s under the noise model (GLS only): sqrt of the diagonal of
  /// C - J (J' C^-1 J)^-1 J', C the dwell means' covariance, J the linearised design.
  std::optional<double> residual_sigma_model_rad_s;
  double tilt_correction_rad_s = 0;  ///< subtracted from the mean (tiltmeter)
};

struct DisturbedSegment {
  double t_start_s = 0, t_end_s = 0;
  long line_first = 0, line_last = 0;
  double deviation_sigma = 0;  ///< |window mean - dwell reference| in sigma of a window mean
  bool excluded = false;
  std::string channel;  ///< "gyro", "gyro x", "accel z", ...
};

/// Strapdown: one detection window (bounded: at most 4096), for the plot and for inspection.
struct WindowPoint {
  double t_mid_s = 0;
  Vec3 rate_frd_rad_s = Vec3::Zero();
  Vec3 force_frd_m_s2 = Vec3::Zero();
  double heading_perturbation_rad = 0;  ///< linear heading of this window minus the record's
  bool disturbed = false;
};

struct AzimuthSolution {
  std::string method;         ///< "least-squares", "generalised-least-squares", "carousel", "strapdown"
  std::string method_reason;  ///< strapdown auto: why this estimator (the test and its figures)
  /// How the stated sigma was found, when the solver says more than "noise model" / "residuals"
  /// (strapdown inertial and kalman: the sub-window scatter; see docs/alignment.md).
  std::string sigma_basis;
  SolveReductions reductions;
  std::string polar_motion_source = "none";  ///< "fixed", "eop", "scenario" or "none"
  double xp_rad = 0.0, yp_rad = 0.0;         ///< polar motion used for the reductions
  double azimuth_rad = 0.0;                  ///< [0, 2 pi): platform x axis (single-axis) / forward axis (strapdown)
  double sigma_residual_rad = 0.0;           ///< 1 sigma from the residuals
  std::optional<double> sigma_model_rad;     ///< 1 sigma from the noise model
  /// Strapdown: 1 sigma of the unseparable constant biases (systematic; not in the residuals). The
  /// stated sigma is hypot(random part, this); see total_sigma().
  std::optional<double> sigma_bias_rad;
  std::optional<double> sigma_calibration_rad;  ///< 1 sigma of the instrument constant applied
  /// Factor on the random part of the stated sigma because the data reject it (1 = none): the
  /// Birge ratio sqrt(chi2/dof) when it exceeds 1 for a sigma from the residuals; the same ratio
  /// when chi2 rejects the noise model at the 1 % level (single-axis indexed solves).
  double sigma_inflation = 1.0;
  std::string sigma_inflation_basis;                    ///< why (empty when 1)
  std::optional<double> crb_rad;                        ///< Cramér–Rao bound (noise model)
  std::optional<double> report_difference_azimuth_rad;  ///< report's asin(-W/(Omega cos L)), four positions
  std::optional<double> report_difference_sigma_rad;    ///< its exact sigma under the noise model
  std::vector<std::string> parameter_names;             ///< SingleAxisModel::names() (or azimuth, pitch, roll)
  Eigen::VectorXd parameters;
  Eigen::MatrixXd covariance;  ///< of the parameters (residual-scaled for OLS, model for GLS)
  /// GLS on dwell means: the azimuth's weight on each dwell mean, dA/dm_k (rad per rad/s).
  std::vector<double> azimuth_weights_rad_per_rad_s;
  double chi2 = 0.0;
  int dof = 0;
  std::string chi2_basis;           ///< what the chi-square tests
  double epoch_s = 0.0;             ///< the time the estimate refers to (midpoint of the data used)
  double sample_sigma_rad_s = 0.0;  ///< white-noise std per sample from the residuals
  double sample_interval_s = 0.0;
  std::optional<double> horizontal_rate_ratio;  ///< |(X, Y)| / (Omega cos L), unconstrained fit
  // strapdown
  std::optional<double> pitch_rad, roll_rad, implied_latitude_rad;
  std::optional<Vec3> tilt_rate_b_rad_s;  ///< compensated tilt rate (strapdown)
  std::optional<Vec3> mean_rate_b_rad_s, mean_force_b_m_s2;
  std::vector<DwellSummary> dwells;  ///< positions; for carouseling 5-deg table-angle bins (t fields 0)
  std::vector<WindowPoint> windows;  ///< strapdown
  std::vector<DisturbedSegment> disturbances;
  std::vector<std::string> warnings;
  long samples_used = 0;
  long rows_read = 0;
  double t_first_s = 0, t_last_s = 0;
};
/// The stated 1 sigma of the azimuth (rad): the noise model's if given, else the residuals',
/// times sigma_inflation, combined with the systematic bias part (strapdown) and the instrument
/// calibration in quadrature.
inline double total_sigma(const AzimuthSolution& s) {
  const double random = s.sigma_model_rad.value_or(s.sigma_residual_rad) * s.sigma_inflation;
  const double with_bias = s.sigma_bias_rad ? std::hypot(random, *s.sigma_bias_rad) : random;
  return s.sigma_calibration_rad ? std::hypot(with_bias, *s.sigma_calibration_rad) : with_bias;
}

/// Streaming single-axis solver for an indexed schedule: feed samples (rad/s, rad, s; LogReader's
/// SI) in time order, then finish(). A new dwell starts where the position index (or, with a table
/// mount, the table angle) changes; each dwell is cut into detection windows and tested for
/// disturbances (the detector shared with the strapdown solver) and kept as exact moments
/// (constant memory). finish() runs by step: assemble the quadratic form, observability, the
/// ordinary Earth-rate-constrained fit (estimate/least_squares.hpp constrained_azimuth_fit), GLS
/// on the dwell means under a noise model (the Cramér–Rao bound for Gaussian means), summaries,
/// the report's difference (Eq. 5) when the dwells are its four positions, diagnostics.
/// config.carousel is ignored.
class IndexedSolver {
 public:
  IndexedSolver(SingleAxisConfig config, std::string source);
  ~IndexedSolver();
  void add(const LogSample& s);
  /// Solves; throws meridian::Error (naming the source and last line) when the data cannot
  /// determine the unknowns (too few positions, unobservable parameters).
  AzimuthSolution finish(long rows_read, long last_line);
  /// The live view (online.hpp): finish() of the dwells finished so far (the dwell in progress left
  /// out), read in place; the solver itself is unchanged. Throws as finish() does.
  AzimuthSolution solve_finished_dwells(long rows_read, long last_line) const;
  /// Dwells finished so far (kept or dropped), and the position index of the dwell in progress (0: none).
  int finished_dwells() const;
  int current_position() const;
  struct State;  ///< opaque: the accumulated dwells (src/solve/indexed_solver.cpp)

 private:
  std::unique_ptr<State> s_;
};

/// Streaming single-axis solver for a continuously rotating table (needs config.table_mount and
/// the table angle per sample): every sample is its own position; the per-sample quadratic form
/// gives the ordinary fit, and under a noise model one-pass recursions give its exact sandwich
/// variance (docs/solve.md "Carouseling"). config.carousel is ignored.
class CarouselSolver {
 public:
  CarouselSolver(SingleAxisConfig config, std::string source);
  ~CarouselSolver();
  /// A copy of the accumulated state (online.hpp: the live estimate is finish() on a copy).
  CarouselSolver(const CarouselSolver& other);
  void add(const LogSample& s);
  AzimuthSolution finish(long rows_read, long last_line);
  struct State;  ///< opaque: the quadratic form and recursions (src/solve/carousel_solver.cpp)

 private:
  std::unique_ptr<State> s_;
};

/// The indexed or the carousel solver, as config.carousel says.
class SingleAxisSolver {
 public:
  SingleAxisSolver(SingleAxisConfig config, std::string source);
  ~SingleAxisSolver();
  void add(const LogSample& s);
  AzimuthSolution finish(long rows_read, long last_line);
  /// The solver in use (the other is null), for the live view (online.hpp).
  const IndexedSolver* indexed() const { return indexed_.get(); }
  const CarouselSolver* carousel() const { return carousel_.get(); }

 private:
  std::unique_ptr<IndexedSolver> indexed_;
  std::unique_ptr<CarouselSolver> carousel_;
};

/// Reads the whole log through the solver.
AzimuthSolution solve_single_axis(LogReader& reader, const SingleAxisConfig& config);

}  // namespace meridian::inline solve
