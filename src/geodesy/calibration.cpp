#include "meridian/geodesy/calibration.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include "meridian/io/atomic_file.hpp"
#include "meridian/io/input_file.hpp"
#include "meridian/version.hpp"
#include <fstream>
#include <sstream>

#include "meridian/io/detail/toml_reader.hpp"
#include "meridian/geodesy/eop.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/statistics.hpp"

namespace meridian::inline geodesy {

namespace u = units;
using io::TableReader;

CalibrationResult calibrate_baseline(const CalibrationInput& in) {
  const std::size_t n = in.azimuth_gyro_rad.size();
  if (n < 2) throw Error(fmt::format("{}: a calibration needs at least 2 observations, got {}", in.source, n));
  if (!in.sigma_rad.empty() && in.sigma_rad.size() != n)
    throw Error(fmt::format("{}: {} sigmas for {} observations (give sigma for all or none)", in.source,
                            in.sigma_rad.size(), n));
  // An azimuth is measured from the meridian, which a pole does not have: within kMaxLatitudeDeg
  // (89.9 deg, as every Meridian solve) the polar-motion and Laplace terms (sec, tan of latitude) stay finite.
  if (!(std::abs(in.from_lat_rad) < kMaxLatitudeDeg * u::deg))
    throw_input_error({in.source, 0, "baseline.from_latitude_deg"},
                      fmt::format("the baseline starts at latitude {} deg: an azimuth needs |latitude| < {} deg (at a "
                                  "pole every direction is south or north)",
                                  in.from_lat_rad / u::deg, kMaxLatitudeDeg));
  CalibrationResult r;
  double s12 = 0.0, azi1 = 0.0, azi2 = 0.0;
  GeographicLib::Geodesic::WGS84().Inverse(in.from_lat_rad / u::deg, in.from_lon_rad / u::deg, in.to_lat_rad / u::deg,
                                           in.to_lon_rad / u::deg, s12, azi1, azi2);
  if (!(s12 > 0.0)) throw Error(in.source + ": the baseline's two points coincide");
  r.geodesic_azimuth_rad = azi1 * u::deg;
  r.distance_m = s12;
  // Geodetic -> astronomic (CTP) by the inverse Laplace equation, then CTP -> instantaneous pole.
  double A = r.geodesic_azimuth_rad;
  double lat_astro = in.from_lat_rad, lon_astro = in.from_lon_rad;
  std::vector<std::string> parts{"geodesic azimuth (WGS84)"};
  if (in.deflection) {
    A = astronomic_azimuth(A, in.from_lat_rad, *in.deflection, in.zenith_rad);
    lat_astro = in.from_lat_rad + in.deflection->xi_rad;
    lon_astro = in.from_lon_rad + in.deflection->eta_rad / std::cos(in.from_lat_rad);
    parts.push_back("Laplace (deflection)");
  }
  if (in.polar_motion.xp_rad != 0.0 || in.polar_motion.yp_rad != 0.0) {
    A += polar_motion_azimuth_correction(lat_astro, lon_astro, in.polar_motion);
    parts.push_back("polar motion (" + in.polar_motion_source + ")");
  }
  r.reference_azimuth_rad = A;
  r.reference = parts[0];
  for (std::size_t k = 1; k < parts.size(); ++k) r.reference += " + " + parts[k];
  if (parts.size() == 1) r.reference += "; no deflection or polar motion given: the constant absorbs them";

  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i) d[i] = std::remainder(in.azimuth_gyro_rad[i] - A, 2.0 * u::pi);
  r.n = n;
  double sum = 0.0;
  for (double v : d) sum += v;
  r.constant_rad = sum / n;
  double ss = 0.0;
  for (double v : d) ss += (v - r.constant_rad) * (v - r.constant_rad);
  r.std_dev_rad = std::sqrt(ss / (n - 1));
  // Observations that agree exactly give a scatter of 0, which is no statement of uncertainty: the
  // unweighted path has nothing else to state a sigma from.
  if (in.sigma_rad.empty() && !(r.std_dev_rad > 0.0))
    throw_input_error({in.source, 0, "observation"},
                      fmt::format("the {} observations agree exactly: their scatter gives no sigma; give each "
                                  "observation its sigma_arcsec",
                                  n));
  r.std_error_rad = r.std_dev_rad / std::sqrt(double(n));
  for (double v : d) r.residual_rad.push_back(v - r.constant_rad);
  if (!in.sigma_rad.empty()) {
    double sw = 0.0, swd = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!(in.sigma_rad[i] >= 1e-6 * u::arcsec && in.sigma_rad[i] < 1e7 * u::arcsec))
        throw_input_error(
            {in.source, in.line.size() > i ? in.line[i] : 0, fmt::format("observation[{}].sigma_arcsec", i)},
            fmt::format("expected a standard deviation in [1e-6, 1e7) arcsec, got {}", in.sigma_rad[i] / u::arcsec));
      const double w = 1.0 / (in.sigma_rad[i] * in.sigma_rad[i]);
      sw += w;
      swd += w * d[i];
    }
    r.weighted = true;
    r.weighted_constant_rad = swd / sw;
    r.weighted_internal_error_rad = 1.0 / std::sqrt(sw);
    double chi2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double z = (d[i] - r.weighted_constant_rad) / in.sigma_rad[i];
      chi2 += z * z;
    }
    r.chi2 = chi2;
    r.dof = static_cast<int>(n) - 1;
    r.weighted_external_error_rad = r.weighted_internal_error_rad * std::sqrt(chi2 / r.dof);
  }
  // Headline: never below the internal error, nor below the scatter's error with its Student-t factor.
  const double p68 = 0.5 * (1.0 + std::erf(1.0 / std::sqrt(2.0)));  // 0.8413: two-sided 68.27 %
  r.student_t_factor = student_t_quantile(p68, static_cast<double>(n - 1));
  const double external = (r.weighted ? r.weighted_external_error_rad : r.std_error_rad) * r.student_t_factor;
  r.headline_constant_rad = r.weighted ? r.weighted_constant_rad : r.constant_rad;
  const std::string ext =
      fmt::format("external (scatter of {} observations, Student-t k = {:.3f})", n, r.student_t_factor);
  if (r.weighted && r.weighted_internal_error_rad >= external) {
    r.sigma_rad = r.weighted_internal_error_rad;
    r.sigma_basis = "internal (the observations' own sigmas)";
  } else {
    r.sigma_rad = external;
    r.sigma_basis = ext;
  }
  return r;
}

namespace {

double read_lat(io::TableReader& r, const char* key) {
  const double v = r.required_number(key);
  if (!(std::abs(v) <= 90.0)) r.fail(key, fmt::format("expected a latitude in degrees in [-90, 90], got {}", v));
  return v * u::deg;
}

double read_lon(io::TableReader& r, const char* key) {
  const double v = r.required_number(key);
  if (!(v >= -360.0 && v <= 360.0))
    r.fail(key, fmt::format("expected a longitude in degrees in [-360, 360], got {}", v));
  return v * u::deg;
}

}  // namespace

std::string calibration_file_toml(const CalibrationInput& in, const CalibrationResult& r) {
  // Provenance in library terms (the function and the request field that reads the file), not a
  // front end's command line.
  std::string t = fmt::format(
      "# Instrument calibration written by Meridian {} (calibrate_file: instrument constant on a known baseline) "
      "from {}.\n",
      version_string, in.source);
  t += "# Apply it as the calibration file of a solve or a reduction (docs/geodesy.md):\n";
  t += "# corrected azimuth = gyro azimuth - instrument_constant_arcsec.\n[calibration]\n";
  t += fmt::format("instrument_constant_arcsec = {:.17g}\n", r.headline_constant_rad / u::arcsec);
  t += fmt::format("sigma_arcsec = {:.17g}\n", r.sigma_rad / u::arcsec);
  std::string basis = r.sigma_basis;
  for (char& c : basis)
    if (c == '"' || c == '\\') c = '\'';
  t += fmt::format("sigma_basis = \"{}\"\n", basis);
  t += fmt::format("observations = {}\n", r.n);
  t += fmt::format("from_latitude_deg = {:.12f}\nfrom_longitude_deg = {:.12f}\n", in.from_lat_rad / u::deg,
                   in.from_lon_rad / u::deg);
  t += fmt::format("to_latitude_deg = {:.12f}\nto_longitude_deg = {:.12f}\n", in.to_lat_rad / u::deg,
                   in.to_lon_rad / u::deg);
  if (!in.epoch_utc.empty()) t += fmt::format("epoch_utc = \"{}\"\n", in.epoch_utc);
  return t;
}

InstrumentCalibration parse_instrument_calibration(std::string_view toml_text, const std::string& file) {
  const toml::table root = io::parse_toml(toml_text, file);
  io::TableReader top(root, file, "");
  const toml::table* c = top.table("calibration");
  if (!c)
    throw_input_error({file, 0, "calibration"},
                      "missing table [calibration]: not a calibration file (a calibration on a known baseline "
                      "writes one)");
  io::TableReader r(*c, file, "calibration");
  r.expect({"instrument_constant_arcsec", "sigma_arcsec", "sigma_basis", "observations", "from_latitude_deg",
            "from_longitude_deg", "to_latitude_deg", "to_longitude_deg", "epoch_utc"});
  InstrumentCalibration k;
  k.source = file;
  k.constant_rad = r.required_number("instrument_constant_arcsec") * u::arcsec;
  if (!(std::abs(k.constant_rad) <= u::pi)) r.fail("instrument_constant_arcsec", "expected |constant| <= 180 deg");
  const double s = r.required_number("sigma_arcsec");
  if (!(s >= 0.0 && s < 1e7))
    r.fail("sigma_arcsec", fmt::format("expected a standard deviation >= 0 arcsec, got {}", s));
  k.sigma_rad = s * u::arcsec;
  k.sigma_basis = r.string("sigma_basis").value_or("");
  if (auto n = r.number("observations")) {
    if (!(*n >= 2 && *n <= 1e9 && *n == std::floor(*n))) r.fail("observations", "expected a whole number >= 2");
    k.observations = static_cast<int>(*n);
  }
  k.from_lat_rad = read_lat(r, "from_latitude_deg");
  k.from_lon_rad = read_lon(r, "from_longitude_deg");
  k.to_lat_rad = read_lat(r, "to_latitude_deg");
  k.to_lon_rad = read_lon(r, "to_longitude_deg");
  k.epoch_utc = r.string("epoch_utc").value_or("");
  r.finish();
  top.finish();
  return k;
}

InstrumentCalibration load_instrument_calibration(const std::string& path) {
  return parse_instrument_calibration(io::read_text_file(path, "calibration file"), path);
}

CalibrationInput parse_calibration(std::string_view toml_text, const std::string& file) {
  const toml::table root = io::parse_toml(toml_text, file);
  io::TableReader top(root, file, "");
  CalibrationInput in;
  in.source = file;
  const toml::table* b = top.table("baseline");
  if (!b)
    throw_input_error({file, 0, "baseline"},
                      "missing required table [baseline] (from_/to_ latitude_deg, longitude_deg)");
  {
    io::TableReader r(*b, file, "baseline");
    r.expect({"from_latitude_deg", "from_longitude_deg", "to_latitude_deg", "to_longitude_deg", "zenith_deg"});
    in.from_lat_rad = read_lat(r, "from_latitude_deg");
    in.from_lon_rad = read_lon(r, "from_longitude_deg");
    in.to_lat_rad = read_lat(r, "to_latitude_deg");
    in.to_lon_rad = read_lon(r, "to_longitude_deg");
    if (auto z = r.number("zenith_deg")) {
      if (!(*z > 0.0 && *z < 180.0))
        r.fail("zenith_deg", fmt::format("expected a zenith distance in (0, 180) deg, got {}", *z));
      in.zenith_rad = *z * u::deg;
    }
    r.finish();
  }
  in.polar_motion_source = "none";
  if (const toml::table* t = top.table("reduction")) {
    io::TableReader r(*t, file, "reduction");
    const auto xi = r.number("xi_arcsec"), eta = r.number("eta_arcsec");
    if (xi.has_value() != eta.has_value())
      r.fail(xi ? "eta_arcsec" : "xi_arcsec", "give both xi_arcsec and eta_arcsec (the deflection of the vertical)");
    if (xi) in.deflection = DeflectionOfVertical{*xi * u::arcsec, *eta * u::arcsec};
    const auto x = r.number("polar_motion_x_arcsec"), y = r.number("polar_motion_y_arcsec");
    const auto epoch = r.string("epoch_utc"), eop = r.string("eop_file");
    if (x.has_value() != y.has_value())
      r.fail(x ? "polar_motion_y_arcsec" : "polar_motion_x_arcsec",
             "give both polar_motion_x_arcsec and polar_motion_y_arcsec");
    if (epoch.has_value() != eop.has_value())
      r.fail(epoch ? "eop_file" : "epoch_utc", "epoch_utc and eop_file go together");
    if (x && epoch)
      r.fail("epoch_utc", "give either polar_motion_x_arcsec/_y_arcsec or epoch_utc with eop_file, not both");
    if (x) {
      in.polar_motion = {*x * u::arcsec, *y * u::arcsec};
      in.polar_motion_source = "fixed";
    }
    if (epoch) {
      const UtcEpoch t0 = parse_utc_epoch(*epoch, r.where("epoch_utc"));
      in.epoch_utc = t0.iso();
      const std::string base = std::filesystem::path(file).parent_path().string();
      const std::string path = resolve_eop_path(*eop, base);
      try {
        const EopSample s = EopTable::load(path).at(t0);
        in.polar_motion = {s.xp_rad, s.yp_rad};
        in.polar_motion_source = fmt::format("{} at {}{}", path, t0.iso(), s.predicted() ? ", PREDICTED" : "");
      } catch (const Error& e) {
        r.fail("eop_file", e.what());
      }
    }
    r.finish();
  }
  const toml::node* obs = top.node("observation");
  if (!obs || !obs->as_array())
    throw_input_error({file, 0, "observation"}, "missing [[observation]] tables (azimuth_deg, optional sigma_arcsec)");
  int i = 0;
  for (auto&& e : *obs->as_array()) {
    const std::string prefix = fmt::format("observation[{}]", i++);
    const toml::table* t = e.as_table();
    if (!t)
      throw_input_error({file, static_cast<int>(e.source().begin.line), prefix}, "expected a table [[observation]]");
    io::TableReader r(*t, file, prefix);
    r.expect({"azimuth_deg", "sigma_arcsec", "label"});
    const double a = r.required_number("azimuth_deg");
    if (!(a >= -360.0 && a <= 360.0))
      r.fail("azimuth_deg", fmt::format("expected an azimuth in degrees in [-360, 360], got {}", a));
    in.azimuth_gyro_rad.push_back(a * u::deg);
    in.line.push_back(static_cast<int>(t->source().begin.line));
    if (auto s = r.number("sigma_arcsec")) {
      // 1e-6 arcsec (a microarcsecond) and up: 1/sigma^2 of a smaller one overflows to infinity.
      if (!(*s >= 1e-6 && *s < 1e7))
        r.fail("sigma_arcsec", fmt::format("expected a standard deviation in [1e-6, 1e7) arcsec, got {}", *s));
      if (in.sigma_rad.size() + 1 != in.azimuth_gyro_rad.size())
        r.fail("sigma_arcsec", "give sigma_arcsec for every observation or for none");
      in.sigma_rad.push_back(*s * u::arcsec);
    } else if (!in.sigma_rad.empty()) {
      r.fail("azimuth_deg",
             "this observation has no sigma_arcsec but earlier ones do: give it for every observation or for none");
    }
    r.string("label");
    r.finish();
  }
  if (in.azimuth_gyro_rad.size() < 2)
    throw_input_error({file, 0, "observation"},
                      fmt::format("a calibration needs at least 2 observations, got {}", in.azimuth_gyro_rad.size()));
  top.finish();
  return in;
}

CalibrationInput load_calibration(const std::string& path) {
  return parse_calibration(io::read_text_file(path, "calibration file"), path);
}

CalibrationOutcome calibrate_file(const std::string& file, const std::string& write) {
  CalibrationOutcome out{load_calibration(file), {}};
  out.result = calibrate_baseline(out.input);
  if (!write.empty()) io::write_file_atomic(write, calibration_file_toml(out.input, out.result));
  return out;
}

}  // namespace meridian::inline geodesy
