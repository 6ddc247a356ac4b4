// From a scenario file to a grid azimuth with its 1 sigma, through Meridian's public headers: what
// `meridian simulate`, `meridian solve` and `meridian reduce` do, in one program.
//   1. load_scenario: the site, the platform's true azimuth, the schedule and the gyro noise;
//   2. simulate: the exact four-position run (Rhoades 1972 Eqs. 1 and 4), one noise realisation;
//   3. IndexedSolver: the Earth-rate-constrained least squares, weighted by the scenario's noise
//      model (docs/solve.md), fed the samples in memory as a LogReader would;
//   4. reduce: instantaneous pole -> conventional pole (the scenario's x_p, y_p) -> geodetic (no
//      deflection given: xi = eta = 0) -> UTM grid, each with its propagated 1 sigma (docs/geodesy.md).
// usage: example SCENARIO.toml [SEED]
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <meridian/meridian.hpp>

namespace u = meridian::units;

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s SCENARIO.toml [SEED]\n", argv[0]);
    return 2;
  }
  try {
    const meridian::Scenario sc = meridian::load_scenario(argv[1]);
    const std::uint64_t seed = argc == 3 ? std::stoull(argv[2]) : 1;

    // 2. One realisation of the run: every sample, with the scenario's gyro noise.
    const auto noise = meridian::make_gyro_noise(sc.noise, seed);
    meridian::SimulationOptions options;
    options.keep_samples = true;
    options.noise = noise.get();
    const meridian::SimulationResult run = meridian::simulate(sc, options);
    const meridian::SampleStream& samples = run.samples;

    // 3. Solve: the site and schedule the estimator is given, the noise model for the weights.
    meridian::SingleAxisConfig config;
    config.latitude_rad = sc.site.latitude_used_rad;
    config.earth_rate_rad_s = sc.earth.rate_rad_s;
    config.gravity_m_s2 = sc.site.gravity_m_s2;
    config.triads = sc.schedule.positions;
    if (!sc.noise.empty()) config.noise_model = sc.noise;
    meridian::IndexedSolver solver(config, sc.source);
    const double dt_s = 1.0 / sc.schedule.sample_rate_hz;
    const long n = static_cast<long>(samples.t_s.size());
    for (long i = 0; i < n; ++i) {
      meridian::LogSample s;
      s.t_s = s.t_mid_s = samples.t_s[i];  // a rate sample is the mean over the interval centred here
      s.dt_s = dt_s;
      s.gyro_rad_s[0] = samples.rate_rad_s[i];
      s.position = samples.position[i];
      s.line = i + 1;
      solver.add(s);
    }
    const meridian::AzimuthSolution solution = solver.finish(n, n);
    const double sigma_rad = meridian::total_sigma(solution);

    // 4. Reduce to the grid. The solved azimuth is within (-90, 90] deg (the four positions sense
    // sin A only), so it is near 0 or 360 deg here; reduce takes [-360, 360].
    meridian::ReduceRequest reduce;
    reduce.azimuth_deg = solution.azimuth_rad / u::deg;
    reduce.azimuth_sigma_arcsec = sigma_rad / u::arcsec;
    reduce.latitude_deg = sc.site.latitude_rad / u::deg;
    reduce.longitude_deg = sc.site.longitude_rad / u::deg;
    reduce.reduction.xp_arcsec = sc.earth.xp_rad / u::arcsec;
    reduce.reduction.yp_arcsec = sc.earth.yp_rad / u::arcsec;
    reduce.reduction.xi_arcsec = 0.0;
    reduce.reduction.eta_arcsec = 0.0;
    reduce.reduction.utm = true;
    const meridian::ReduceResult reduced = meridian::reduce(reduce);

    // Azimuths as signed arcsec about north, (-180, 180] deg.
    const auto signed_arcsec = [](double a_rad) { return std::remainder(a_rad, 2 * u::pi) / u::arcsec; };
    const double truth = signed_arcsec(sc.platform.attitude_mid.eps_D);
    const double solved = signed_arcsec(solution.azimuth_rad);
    std::printf("scenario            %s (%ld samples, seed %llu)\n", sc.source.c_str(), n,
                static_cast<unsigned long long>(seed));
    std::printf("true azimuth        %+.4f arcsec\n", truth);
    std::printf("solved azimuth      %+.4f arcsec  1 sigma %.4f arcsec  (%s)\n", solved, sigma_rad / u::arcsec,
                solution.method.c_str());
    std::printf("error               %+.4f arcsec = %+.2f sigma\n", solved - truth,
                (solved - truth) / (sigma_rad / u::arcsec));
    const meridian::AstronomicFix& ctp = reduced.azimuths.ctp;
    const meridian::GridAzimuth& grid = *reduced.azimuths.grid;
    std::printf("conventional pole   %+.4f arcsec  1 sigma %.4f arcsec  at latitude %.9f deg, longitude %.9f deg\n",
                signed_arcsec(ctp.azimuth_rad), reduced.sigmas.ctp_sigma_rad / u::arcsec, ctp.latitude_rad / u::deg,
                ctp.longitude_rad / u::deg);
    std::printf("grid (UTM %d%s)      %+.4f arcsec  1 sigma %.4f arcsec  convergence %+.9f deg\n", grid.point.zone,
                grid.point.north ? "N" : "S", signed_arcsec(grid.azimuth_rad),
                *reduced.sigmas.grid_sigma_rad / u::arcsec, grid.point.convergence_rad / u::deg);
    return 0;
  } catch (const meridian::Error& e) {
    std::fprintf(stderr, "example: error: %s\n", e.what());
    return 1;
  }
}
