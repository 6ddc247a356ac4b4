#include "meridian/report/geodesy_report.hpp"
#include "meridian/report/output.hpp"

#include <cmath>
#include <fmt/format.h>

#include "meridian/core/units.hpp"
#include "report/detail/json.hpp"

namespace meridian::inline report {

namespace u = units;

detail::json detail::number_or_null(double v) { return std::isnan(v) ? detail::json(nullptr) : detail::json(v); }

detail::json detail::eop_value(const EopTable& table, const UtcEpoch& epoch, const EopSample& s) {
  detail::json j;
  j["file"] = table.source();
  j["kind"] = eop_kind_key(table.kind());
  j["bulletin"] = table.kind() == EopKind::Finals2000A ? detail::json(table.bulletin() == EopBulletin::A ? "A" : "B")
                                                       : detail::json(nullptr);
  j["epoch_utc"] = epoch.iso();
  j["mjd_utc"] = s.mjd_utc;
  j["xp_arcsec"] = s.xp_rad / u::arcsec;
  j["yp_arcsec"] = s.yp_rad / u::arcsec;
  j["ut1_utc_s"] = s.ut1_utc_s;
  j["tai_utc_s"] = s.tai_minus_utc_s;
  j["xp_sigma_arcsec"] = number_or_null(s.xp_sigma_rad / u::arcsec);
  j["yp_sigma_arcsec"] = number_or_null(s.yp_sigma_rad / u::arcsec);
  j["ut1_utc_sigma_s"] = number_or_null(s.ut1_sigma_s);
  j["predicted"] = s.predicted();
  j["pm_predicted"] = s.pm_predicted;
  j["ut1_predicted"] = s.ut1_predicted;
  j["dubious_leap_seconds"] = s.dubious_leap_seconds;
  j["interpolation"] = "linear (x_p, y_p, UT1-TAI) between daily rows";
  j["rows_mjd"] = {s.row_mjd[0], s.row_mjd[1]};
  j["rows_line"] = {s.row_line[0], s.row_line[1]};
  j["warnings"] = eop_warnings(table, s);
  return j;
}

std::string eop_json(const EopTable& table, const UtcEpoch& epoch, const EopSample& s) {
  return detail::document(detail::eop_value(table, epoch, s));
}

std::string eop_table(const EopTable& table, const UtcEpoch& epoch, const EopSample& s) {
  std::string out;
  out += fmt::format("file        {} ({}{})\n", table.source(), eop_kind_name(table.kind()),
                     table.kind() == EopKind::Finals2000A
                         ? (table.bulletin() == EopBulletin::A ? ", Bulletin A" : ", Bulletin B")
                         : "");
  out += fmt::format("epoch       {}  (MJD {:.6f} UTC)\n", epoch.iso(), s.mjd_utc);
  auto sig = [](double v, double unit, const char* fmtspec) {
    return std::isnan(v) ? std::string("   n/a") : fmt::format(fmt::runtime(fmtspec), v / unit);
  };
  out += fmt::format("x_p         {:+.6f} arcsec   (file error {} arcsec)\n", s.xp_rad / u::arcsec,
                     sig(s.xp_sigma_rad, u::arcsec, "{:.6f}"));
  out += fmt::format("y_p         {:+.6f} arcsec   (file error {} arcsec)\n", s.yp_rad / u::arcsec,
                     sig(s.yp_sigma_rad, u::arcsec, "{:.6f}"));
  out +=
      fmt::format("UT1-UTC     {:+.7f} s        (file error {} s)\n", s.ut1_utc_s, sig(s.ut1_sigma_s, 1.0, "{:.7f}"));
  out += fmt::format("TAI-UTC     {:.0f} s (ERFA eraDat{})\n", s.tai_minus_utc_s,
                     s.dubious_leap_seconds ? ", year beyond ERFA's leap-second table" : "");
  out += fmt::format("rows        MJD {} (line {}) .. MJD {} (line {}), linear interpolation\n", s.row_mjd[0],
                     s.row_line[0], s.row_mjd[1], s.row_line[1]);
  out += fmt::format("predicted   {}\n", s.predicted() ? "YES (IERS prediction, P flag)" : "no");
  return checked_text(out);
}

std::string reduce_json(const ReduceResult& res) {
  const ReductionInputs& in = res.prep.in;
  const AzimuthReductions& r = res.azimuths;
  const ReductionUncertainty& un = res.sigmas;
  const PreparedReduction& prep = res.prep;
  const bool fixed = prep.polar_motion_source == "fixed";
  const std::optional<double>& t_minus_T = res.arc_to_chord_rad;
  auto opt_arcsec = [](const std::optional<double>& v) { return detail::optional_scaled(v, u::arcsec); };
  detail::json j;
  j["azimuth_instantaneous_deg"] = r.azimuth_instantaneous_rad / u::deg;
  j["sigma_arcsec"] = res.observed_sigma_rad() / u::arcsec;
  j["azimuth_ctp_sigma_arcsec"] = un.ctp_sigma_rad / u::arcsec;
  j["azimuth_geodetic_sigma_arcsec"] = opt_arcsec(un.geodetic_sigma_rad);
  j["azimuth_grid_sigma_arcsec"] = opt_arcsec(un.grid_sigma_rad);
  const detail::json null;
  j["instrument_constant_arcsec"] = prep.calibration ? detail::json(prep.calibration->constant_rad / u::arcsec) : null;
  j["instrument_constant_sigma_arcsec"] =
      prep.calibration ? detail::json(prep.calibration->sigma_rad / u::arcsec) : null;
  j["calibration_file"] = prep.calibration ? detail::json(prep.calibration->source) : null;
  j["latitude_instantaneous_deg"] = res.latitude_deg;
  j["longitude_instantaneous_deg"] = res.longitude_deg;
  j["xp_arcsec"] = in.polar_motion.xp_rad / u::arcsec;
  j["yp_arcsec"] = in.polar_motion.yp_rad / u::arcsec;
  j["polar_motion_source"] = fixed ? "fixed" : "eop";
  j["eop"] = prep.eop ? detail::eop_value(*prep.eop->table, prep.eop->epoch, prep.eop->sample) : null;
  j["azimuth_ctp_deg"] = r.ctp.azimuth_rad / u::deg;
  j["latitude_ctp_deg"] = r.ctp.latitude_rad / u::deg;
  j["longitude_ctp_deg"] = r.ctp.longitude_rad / u::deg;
  j["polar_motion_correction_arcsec"] = r.polar_motion_correction_rad / u::arcsec;
  for (const char* k :
       {"xi_arcsec", "eta_arcsec", "zenith_deg", "azimuth_geodetic_deg", "latitude_geodetic_deg",
        "longitude_geodetic_deg", "laplace_correction_arcsec", "grid", "azimuth_grid_deg", "convergence_deg",
        "easting_m", "northing_m", "scale_factor", "arc_to_chord_arcsec", "chord_bearing_deg"})
    j[k] = null;  // filled below when the stage was asked for
  if (r.geodetic) {
    j["xi_arcsec"] = in.deflection->xi_rad / u::arcsec;
    j["eta_arcsec"] = in.deflection->eta_rad / u::arcsec;
    j["zenith_deg"] = in.zenith_rad / u::deg;
    j["azimuth_geodetic_deg"] = r.geodetic->azimuth_rad / u::deg;
    j["latitude_geodetic_deg"] = r.geodetic->latitude_rad / u::deg;
    j["longitude_geodetic_deg"] = r.geodetic->longitude_rad / u::deg;
    j["laplace_correction_arcsec"] = r.geodetic->laplace_correction_rad / u::arcsec;
  }
  if (r.grid) {
    j["grid"] = r.grid->point.label;
    j["azimuth_grid_deg"] = r.grid->azimuth_rad / u::deg;
    j["convergence_deg"] = r.grid->point.convergence_rad / u::deg;
    j["easting_m"] = r.grid->point.easting_m;
    j["northing_m"] = r.grid->point.northing_m;
    j["scale_factor"] = r.grid->point.scale;
    if (t_minus_T) {
      j["arc_to_chord_arcsec"] = *t_minus_T / u::arcsec;
      j["chord_bearing_deg"] = (r.grid->azimuth_rad + *t_minus_T) / u::deg;
    }
  }
  j["warnings"] = prep.warnings;
  return detail::document(std::move(j));
}

std::string reduce_table(const ReduceResult& res) {
  const ReductionInputs& in = res.prep.in;
  const AzimuthReductions& r = res.azimuths;
  const ReductionUncertainty& un = res.sigmas;
  const PreparedReduction& prep = res.prep;
  const bool fixed = prep.polar_motion_source == "fixed";
  const std::optional<double>& t_minus_T = res.arc_to_chord_rad;
  auto pm = [](double sg) { return sg > 0 ? fmt::format(" ± {:.4f}\"", sg / u::arcsec) : std::string(); };
  std::string out;
  if (prep.calibration)
    out += fmt::format("instrument constant E {:+.4f}\" ± {:.4f}\" subtracted ({})\n",
                       prep.calibration->constant_rad / u::arcsec, prep.calibration->sigma_rad / u::arcsec,
                       prep.calibration->source);
  out += fmt::format("astronomic, instantaneous pole  {:14.8f} deg{}   (lat {:.8f}, lon {:.8f})\n",
                     r.azimuth_instantaneous_rad / u::deg, pm(res.observed_sigma_rad()), res.latitude_deg,
                     res.longitude_deg);
  out +=
      fmt::format("  polar motion x_p {:+.6f}\", y_p {:+.6f}\" ({}): correction {:+.5f}\"\n",
                  in.polar_motion.xp_rad / u::arcsec, in.polar_motion.yp_rad / u::arcsec,
                  fixed ? std::string("fixed") : prep.eop->table->source(), r.polar_motion_correction_rad / u::arcsec);
  out += fmt::format("astronomic, conventional pole   {:14.8f} deg{}   (lat {:.8f}, lon {:.8f})\n",
                     r.ctp.azimuth_rad / u::deg, pm(un.ctp_sigma_rad), r.ctp.latitude_rad / u::deg,
                     r.ctp.longitude_rad / u::deg);
  if (r.geodetic) {
    out += fmt::format("  deflection xi {:+.3f}\", eta {:+.3f}\", zenith {:.4f} deg: Laplace {:+.4f}\"\n",
                       in.deflection->xi_rad / u::arcsec, in.deflection->eta_rad / u::arcsec, in.zenith_rad / u::deg,
                       r.geodetic->laplace_correction_rad / u::arcsec);
    out += fmt::format("geodetic (WGS84)                {:14.8f} deg{}   (lat {:.8f}, lon {:.8f})\n",
                       r.geodetic->azimuth_rad / u::deg, pm(un.geodetic_sigma_rad.value_or(0.0)),
                       r.geodetic->latitude_rad / u::deg, r.geodetic->longitude_rad / u::deg);
  }
  if (r.grid) {
    out += fmt::format("  {}: convergence {:+.6f} deg, E {:.3f} m, N {:.3f} m, k {:.8f}\n", r.grid->point.label,
                       r.grid->point.convergence_rad / u::deg, r.grid->point.easting_m, r.grid->point.northing_m,
                       r.grid->point.scale);
    out += fmt::format("grid                            {:14.8f} deg{}\n", r.grid->azimuth_rad / u::deg,
                       pm(un.grid_sigma_rad.value_or(0.0)));
    if (t_minus_T)
      out += fmt::format("  arc-to-chord t-T {:+.4f}\": chord bearing {:.8f} deg\n", *t_minus_T / u::arcsec,
                         (r.grid->azimuth_rad + *t_minus_T) / u::deg);
  }
  return checked_text(out);
}

std::string calibration_json(const std::string& file, const CalibrationResult& r) {
  detail::json j;
  j["file"] = file;
  j["geodesic_azimuth_deg"] = r.geodesic_azimuth_rad / u::deg;
  j["distance_m"] = r.distance_m;
  j["reference_azimuth_deg"] = r.reference_azimuth_rad / u::deg;
  j["reference"] = r.reference;
  j["n"] = r.n;
  j["instrument_constant_arcsec"] = r.headline_constant_rad / u::arcsec;
  j["instrument_constant_sigma_arcsec"] = r.sigma_rad / u::arcsec;
  j["sigma_basis"] = r.sigma_basis;
  j["student_t_factor"] = r.student_t_factor;
  j["constant_arcsec"] = r.constant_rad / u::arcsec;
  j["std_dev_arcsec"] = r.std_dev_rad / u::arcsec;
  j["std_error_arcsec"] = r.std_error_rad / u::arcsec;
  // Without a sigma per observation there is no weighted solution: its keys are null.
  auto w = [&](double v) { return r.weighted ? detail::json(v) : detail::json(nullptr); };
  j["weighted_constant_arcsec"] = w(r.weighted_constant_rad / u::arcsec);
  j["weighted_internal_error_arcsec"] = w(r.weighted_internal_error_rad / u::arcsec);
  j["weighted_external_error_arcsec"] = w(r.weighted_external_error_rad / u::arcsec);
  j["chi2"] = w(r.chi2);
  j["dof"] = r.weighted ? detail::json(r.dof) : detail::json(nullptr);
  j["reduced_chi2"] = w(r.weighted ? r.chi2 / r.dof : 0.0);
  detail::json res = detail::json::array();
  for (double v : r.residual_rad) res.push_back(v / u::arcsec);
  j["residuals_arcsec"] = res;
  return detail::document(std::move(j));
}

std::string calibration_table(const CalibrationInput& in, const CalibrationResult& r, const std::string& written) {
  std::string out =
      fmt::format("instrument constant {:+.3f}\" ± {:.3f}\" (1 sigma: {}){}\n", r.headline_constant_rad / u::arcsec,
                  r.sigma_rad / u::arcsec, r.sigma_basis, written.empty() ? "" : "; written to " + written);
  out += fmt::format("baseline         geodesic azimuth {:.8f} deg, {:.3f} m (WGS84, GeographicLib)\n",
                     r.geodesic_azimuth_rad / u::deg, r.distance_m);
  out += fmt::format("reference        {:.8f} deg: {}\n", r.reference_azimuth_rad / u::deg, r.reference);
  out += fmt::format("observations     {}\n", r.n);
  out += fmt::format("constant E       {:+.3f}\" +- {:.3f}\" (standard error; scatter s = {:.3f}\")\n",
                     r.constant_rad / u::arcsec, r.std_error_rad / u::arcsec, r.std_dev_rad / u::arcsec);
  if (r.weighted)
    out += fmt::format(
        "weighted E       {:+.3f}\" +- {:.3f}\" internal, {:.3f}\" external; chi2 = {:.2f} for {} dof (reduced "
        "{:.2f})\n",
        r.weighted_constant_rad / u::arcsec, r.weighted_internal_error_rad / u::arcsec,
        r.weighted_external_error_rad / u::arcsec, r.chi2, r.dof, r.chi2 / r.dof);
  for (std::size_t i = 0; i < r.residual_rad.size(); ++i)
    out +=
        fmt::format("  obs {:3d} (line {:4d})  residual {:+.3f}\"\n", i + 1, in.line[i], r.residual_rad[i] / u::arcsec);
  return checked_text(out);
}

std::string calibration_output(const CalibrationOutcome& c, const std::string& file, const std::string& written,
                               bool json) {
  return json ? calibration_json(file, c.result) + "\n" : calibration_table(c.input, c.result, written);
}

}  // namespace meridian::inline report
