// meridian montecarlo: flags -> MonteCarloRequest -> run_montecarlo (design/requests.hpp) -> report:
// many noisy sequences, each solved; error statistics beside the exact variance.
#include "commands.hpp"
#include "meridian/design/requests.hpp"
#include "meridian/report/noise_report.hpp"

namespace meridian::cli {

Runner register_montecarlo(CLI::App& app, FieldFlags& flags) {
  auto* cmd = app.add_subcommand(
      "montecarlo",
      "Monte Carlo of the azimuth error with gyro noise: mean, variance with confidence intervals, exact variance");
  struct Opts {
    MonteCarloRequest req;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("scenario", o->req.scenario, "scenario file (TOML; noise in [gyro.noise], docs/noise.md)")
      ->required();
  cmd->add_option("--trials", o->req.trials, "number of simulated sequences (>= 2)")
      ->required()
      ->check(in_range(2, 1e9));
  cmd->add_option("--seed", o->req.seed, "64-bit seed; the same seed gives the same results for any --threads")
      ->required();
  cmd->add_option("--threads", o->req.threads, "worker threads (default 1)")->check(in_range(1, kMaxMonteCarloThreads));
  cmd->add_option("--method", o->req.method,
                  "samples: every sample generated; dwell-means: dwell means drawn from their exact joint Gaussian")
      ->check(CLI::IsMember({"samples", "dwell-means"}));
  cmd->add_option("--estimator", o->req.estimator,
                  "report (the difference W, four positions only; their default), ols (default "
                  "otherwise) or gls: the spread of this estimator beside its exact sigma")
      ->check(CLI::IsMember({"report", "ols", "gls"}));
  cmd->add_flag("--json", o->json, "print one JSON object instead of a table");
  flags.register_options(*cmd);
  return [o]() {
    MonteCarloRequest q = o->req;
    ProgressLine progress = ProgressLine::on_terminal("montecarlo", "trials");  // on a terminal only, with an ETA
    q.progress = progress.callback();
    const MonteCarloOutcome r = run_montecarlo(q);
    std::cout << (o->json ? montecarlo_json(r.scenario, r.result) + "\n" : montecarlo_table(r.scenario, r.result));
    return 0;
  };
}

}  // namespace meridian::cli
