// Scenario, simulation, budget, Monte Carlo and schedule design bindings: one library request each
// (design/requests.hpp), as the CLI's commands. Results are dicts whose keys carry their unit (the
// CLI's JSON names); sample streams are NumPy arrays (moved, no copy).
#include <cmath>

#include "bindings.hpp"
#include "meridian/core/units.hpp"
#include "meridian/design/requests.hpp"
#include "meridian/model/scenario.hpp"

namespace meridian::python {

namespace {

constexpr double as = units::arcsec;

py::dict first_order_dict(const FirstOrderBudget& b) {
  py::dict d;
  d["e1_arcsec"] = b.e1_rad / as;
  d["e2_arcsec"] = b.e2_rad / as;
  d["e3_arcsec"] = b.e3_rad / as;
  d["e3_geometric_arcsec"] = b.e3_geometric_rad / as;
  d["e3_pendulous_arcsec"] = b.e3_pendulous_rad / as;
  d["e4_arcsec"] = b.e4_rad / as;
  d["e5_arcsec"] = b.e5_rad / as;
  d["total_first_order_arcsec"] = b.total_rad / as;
  return d;
}

py::dict samples_dict(SampleStream& samples) {
  py::dict s;
  s["t_s"] = to_numpy(std::move(samples.t_s));
  s["position"] = to_numpy(std::move(samples.position));
  s["rate_rad_s"] = to_numpy(std::move(samples.rate_rad_s));
  s["truth_rate_rad_s"] = to_numpy(std::move(samples.truth_rate_rad_s));
  s["input_rate_rad_s"] = to_numpy(std::move(samples.input_rate_rad_s));
  if (!samples.tilt_north_rad.empty()) {  // [platform.disturbance]: the true tilt at t_s
    s["tilt_north_rad"] = to_numpy(std::move(samples.tilt_north_rad));
    s["tilt_east_rad"] = to_numpy(std::move(samples.tilt_east_rad));
  }
  return s;
}

// `meridian simulate` (SimulationRequest -> run_simulation); the samples kept in memory instead of
// a log file.
py::dict simulate(const Scenario& sc, std::uint64_t seed, bool noise, bool samples) {
  SimulationRequest q;
  q.scenario_data = sc;
  q.seed = seed;
  q.no_noise = !noise;
  q.keep_samples = samples;
  SimulationOutcome out;
  {
    py::gil_scoped_release release;
    out = run_simulation(q);
  }
  GyrocompassRun& run = out.run;
  py::dict d;
  d["seed"] = out.seed ? py::object(py::int_(*out.seed)) : py::object(py::none());
  d["position_rates_rad_s"] = to_numpy(std::move(run.sim.position_rates_rad_s));
  d["position_truth_rates_rad_s"] = to_numpy(std::move(run.sim.position_truth_rates_rad_s));
  d["midpoint_s"] = run.sim.midpoint_s;
  d["azimuth_true_arcsec"] = run.azimuth_true_rad / as;
  if (run.estimate) {
    d["W_rad_s"] = run.estimate->W_rad_s;
    d["azimuth_estimate_arcsec"] = run.estimate->azimuth_linear_rad / as;
    d["azimuth_estimate_exact_arcsec"] = run.estimate->azimuth_exact_rad / as;
    d["error_arcsec"] = run.error_linear_rad / as;
    d["error_exact_arcsec"] = run.error_exact_rad / as;
  } else {
    d["azimuth_estimate_arcsec"] = py::none();
  }
  py::dict b = first_order_dict(run.budget);
  if (run.estimate) b["second_order_residual_arcsec"] = (run.error_exact_rad - run.budget.total_rad) / as;
  d["budget"] = b;
  d["e2_sigma_arcsec"] = run.e2_sigma_rad ? py::object(py::float_(*run.e2_sigma_rad / as)) : py::object(py::none());
  d["warnings"] = out.warnings;
  if (samples) d["samples"] = samples_dict(run.sim.samples);
  return d;
}

py::list noise_terms_list(const NoiseBudget& nb) {
  py::list noise;
  for (const auto& t : nb.terms) {
    py::dict x;
    x["name"] = t.name;
    x["preset"] = t.preset;
    x["sigma_arcsec"] = t.sigma_rad / as;
    x["variance_arcsec2"] = t.variance_rad2 / (as * as);
    x["report_formula_sigma_arcsec"] = t.report_formula_variance_rad2
                                           ? py::object(py::float_(std::sqrt(*t.report_formula_variance_rad2) / as))
                                           : py::object(py::none());
    x["report_printed_variance_arcsec2"] = t.report_printed_variance_arcsec2
                                               ? py::object(py::float_(*t.report_printed_variance_arcsec2))
                                               : py::object(py::none());
    noise.append(x);
  }
  return noise;
}

// `meridian budget` (BudgetRequest -> run_budget).
py::dict budget(const Scenario& sc, const std::string& estimator) {
  BudgetRequest q;
  q.scenario_data = sc;
  q.estimator = estimator;
  BudgetOutcome out;
  {
    py::gil_scoped_release release;
    out = run_budget(q);
  }
  const ErrorBudget& eb = out.error;
  py::dict d;
  d["first_order"] = first_order_dict(out.first_order);
  d["noise_terms"] = noise_terms_list(out.noise);
  d["random_total_sigma_arcsec"] = out.noise.random_total_sigma_rad / as;
  py::list terms;
  for (const auto& t : eb.terms) {
    py::dict x;
    x["name"] = t.name;
    x["cause"] = t.cause;
    x["random"] = t.random;
    x["value_arcsec"] = t.value_rad / as;
    terms.append(x);
  }
  d["terms"] = terms;
  d["deterministic_sum_arcsec"] = eb.deterministic_sum_rad / as;
  d["random_sigma_arcsec"] = eb.random_sigma_rad / as;
  d["total_rss_arcsec"] = eb.total_rss_rad / as;
  d["dominant"] = eb.dominant;
  return d;
}

// `meridian montecarlo` (MonteCarloRequest -> run_montecarlo).
py::dict montecarlo(const Scenario& sc, std::uint64_t trials, std::uint64_t seed, unsigned threads,
                    const std::string& method, double confidence, const std::string& estimator) {
  MonteCarloRequest q;
  q.scenario_data = sc;
  q.trials = trials;
  q.seed = seed;
  q.threads = threads;
  q.method = method;
  q.confidence = confidence;
  q.estimator = estimator;
  MonteCarloOutcome out;
  {
    py::gil_scoped_release release;
    out = run_montecarlo(q);
  }
  const MonteCarloResult& r = out.result;
  py::dict d;
  d["trials"] = r.trials;
  d["seed"] = r.seed;
  d["threads"] = r.threads;
  d["method"] = to_string(r.method);
  d["confidence"] = r.confidence;
  d["noise_free_error_arcsec"] = r.deterministic_error_rad / as;
  d["error_mean_arcsec"] = r.error_mean_rad / as;
  d["error_mean_ci_arcsec"] = py::make_tuple(r.error_mean_ci_rad.lo / as, r.error_mean_ci_rad.hi / as);
  d["error_sigma_arcsec"] = std::sqrt(r.error_variance_rad2) / as;
  d["error_sigma_ci_arcsec"] =
      py::make_tuple(std::sqrt(r.error_variance_ci_rad2.lo) / as, std::sqrt(r.error_variance_ci_rad2.hi) / as);
  d["random_total_sigma_arcsec"] = std::sqrt(r.exact_variance_rad2) / as;
  d["elapsed_s"] = r.elapsed_s;
  return d;
}

py::dict point_dict(const DesignPoint& p) {
  py::dict d;
  d["family"] = to_string(p.family);
  d["positions"] = p.positions;
  d["dwell_s"] = p.dwell_s;
  d["revolutions"] = p.revolutions;
  d["total_s"] = p.total_s;
  d["sigma_arcsec"] = p.sigma_rad / as;
  d["crb_sigma_arcsec"] = p.crb_sigma_rad / as;
  return d;
}

py::dict curves_dict(const DesignResult& r) {
  py::dict curves;
  for (const auto& c : r.curves) {
    if (c.empty()) continue;
    std::vector<double> t, s, crb;
    for (const auto& p : c) {
      t.push_back(p.total_s);
      s.push_back(p.sigma_rad / as);
      crb.push_back(p.crb_sigma_rad / as);
    }
    py::dict x;
    x["total_s"] = to_numpy(std::move(t));
    x["sigma_arcsec"] = to_numpy(std::move(s));
    x["crb_sigma_arcsec"] = to_numpy(std::move(crb));
    curves[py::str(to_string(c.front().family))] = x;
  }
  return curves;
}

// `meridian design` without optimize (DesignRequest -> run_design).
py::dict design(const Scenario& sc, double target_arcsec, const std::string& estimator,
                const std::vector<std::string>& families, double min_total_s, double max_total_s,
                std::optional<double> total_s, double carousel_period_s) {
  DesignRequest q;
  q.scenario_data = sc;
  q.target_arcsec = target_arcsec;
  q.estimator = estimator;
  q.families = families;
  q.min_total_s = min_total_s;
  q.max_total_s = max_total_s;
  q.total_s = total_s;
  q.carousel_period_s = carousel_period_s;
  DesignOutcome out;
  {
    py::gil_scoped_release release;
    out = run_design(q);
  }
  const DesignResult& r = out.result;
  py::dict d;
  d["target_arcsec"] = r.target_rad / as;
  d["curves"] = curves_dict(r);
  d["best"] = r.best ? py::object(point_dict(*r.best)) : py::object(py::none());
  d["best_rejected"] = r.best_rejected ? py::object(point_dict(*r.best_rejected)) : py::object(py::none());
  d["reason"] = r.reason;
  return d;
}

}  // namespace

void bind_gyrocompass(py::module_& m) {
  py::class_<Scenario>(m, "Scenario", "A gyrocompass scenario (README, 'Scenario file'); SI inside.")
      .def_static("from_file", &load_scenario, py::arg("path"), "Loads a scenario TOML file.")
      .def_static(
          "from_toml", [](const std::string& text, const std::string& source) { return parse_scenario(text, source); },
          py::arg("text"), py::arg("source") = "<string>", "Parses scenario TOML text.")
      .def_static("default", &default_scenario,
                  "The embedded default scenario (the report's four positions at 45 deg).")
      .def_property_readonly("source", [](const Scenario& s) { return s.source; })
      .def_property_readonly("name", [](const Scenario& s) { return s.name; })
      .def_property_readonly("latitude_deg", [](const Scenario& s) { return s.site.latitude_rad / units::deg; })
      .def_property_readonly("longitude_deg", [](const Scenario& s) { return s.site.longitude_rad / units::deg; })
      .def_property_readonly("gravity_m_s2", [](const Scenario& s) { return s.site.gravity_m_s2; })
      .def_property_readonly("earth_rate_rad_s", [](const Scenario& s) { return s.earth.rate_rad_s; })
      .def_property_readonly("positions",
                             [](const Scenario& s) {
                               std::vector<std::string> v;
                               for (const auto& t : s.schedule.positions) v.push_back(t.label);
                               return v;
                             })
      .def_property_readonly("dwell_s", [](const Scenario& s) { return s.schedule.dwell_s; })
      .def_property_readonly("slew_s", [](const Scenario& s) { return s.schedule.slew_s; })
      .def_property_readonly("sample_rate_hz", [](const Scenario& s) { return s.schedule.sample_rate_hz; })
      .def_property_readonly("total_s", [](const Scenario& s) { return s.schedule.total_s(); })
      .def_property_readonly("has_noise", [](const Scenario& s) { return !s.noise.empty(); })
      .def("__repr__",
           [](const Scenario& s) { return "<meridian.Scenario " + (s.name.empty() ? s.source : s.name) + ">"; });
  m.def("default_scenario_toml", [] { return std::string(default_scenario_toml()); });
  m.def("_simulate", &simulate, py::arg("scenario"), py::arg("seed"), py::arg("noise"), py::arg("samples"));
  m.def("_budget", &budget, py::arg("scenario"), py::arg("estimator") = "");
  m.def("_montecarlo", &montecarlo, py::arg("scenario"), py::arg("trials"), py::arg("seed"), py::arg("threads"),
        py::arg("method"), py::arg("confidence"), py::arg("estimator") = "");
  m.def("_design", &design, py::arg("scenario"), py::arg("target_arcsec"), py::arg("estimator"), py::arg("families"),
        py::arg("min_total_s"), py::arg("max_total_s"), py::arg("total_s") = py::none(),
        py::arg("carousel_period_s") = 60.0);
}

}  // namespace meridian::python
