# CLI tests: each runs the real binary through expect.sh (see its header for the options).
meridian_cli_test(demo_table --stdout "e1  East tilt rate" --stdout "exact error" -- demo)
meridian_cli_test(demo_json --json-key position_rates_rad_s --json-key budget -- demo --json)
meridian_cli_test(version --stdout "meridian [0-9]" -- --version)
meridian_cli_test(no_subcommand --exit 2 -- )
meridian_cli_test(simulate_missing_file --exit 1 --stderr "nope.toml: cannot open" -- simulate nope.toml)
meridian_cli_test(simulate_table --stdout "exact error of the report's estimator" -- simulate ${CLI_DATA}/good.toml)
meridian_cli_test(simulate_json --json-key position_rates_rad_s --json-key azimuth_true_arcsec
  --json-key azimuth_estimate_arcsec --json-key azimuth_estimate_exact_arcsec --json-key error_arcsec --json-key budget
  -- simulate ${CLI_DATA}/good.toml --json)
meridian_cli_test(simulate_log --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_simlog --exists log.csv
  -- simulate ${CLI_DATA}/good.toml --log log.csv)
meridian_cli_test(simulate_unknown_key --exit 1 --stderr "bad_unknown_key.toml:4: key 'site.longitude': unknown key in .site.. valid keys are"
  --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_bad1 --absent log.csv -- simulate ${CLI_DATA}/bad_unknown_key.toml --log log.csv)
meridian_cli_test(simulate_pole --exit 1 --stderr "bad_pole.toml:2: key 'site.latitude_deg': latitude must satisfy"
  --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_bad2 --absent log.csv -- simulate ${CLI_DATA}/bad_pole.toml --log log.csv)
meridian_cli_test(simulate_bad_dwell --exit 1 --stderr "bad_dwell.toml:6: key 'schedule.dwell_s'"
  -- simulate ${CLI_DATA}/bad_dwell.toml --json)
add_test(NAME cli.reproduction_up_to_date COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_reproduction.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.reproduction_up_to_date PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" PASS_REGULAR_EXPRESSION "up to date")
meridian_cli_test(design_json --json-key best --json-key curves --stdout "\"meets_target\": true"
  -- design ${CLI_DATA}/noisy.toml --target-arcsec 300 --families two-position,four-position --json)
meridian_cli_test(design_none --exit 4 --stdout "no schedule up to 600 s meets"
  -- design ${CLI_DATA}/noisy.toml --target-arcsec 1 --max-total-s 600)
meridian_cli_test(design_needs_noise --exit 1 --stderr "has no \\[gyro.noise\\]" -- design ${CLI_DATA}/good.toml --target-arcsec 10)
# meridian solve: a small four-position log, the strapdown record of docs/solve.md, bad logs.
meridian_cli_test(solve_four_table --stdout "azimuth 0\\.00833" --stdout "report's difference" -- solve ${CLI_DATA}/four.csv --schedule four-position --latitude-deg 45)
meridian_cli_test(solve_four_json --json-key azimuth_deg --json-key sigma_deg --json-key warnings --json-key positions -- solve ${CLI_DATA}/four.csv --schedule four-position --latitude-deg 45 --json)
meridian_cli_test(solve_four_plot --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_solve_plot --exists out.svg -- solve ${CLI_DATA}/four.csv --schedule four-position --latitude-deg 45 --plot out.svg)
meridian_cli_test(solve_strapdown_issue --json-key azimuth_deg --json-key sigma_deg --json-key pitch_deg --json-key roll_deg --json-key warnings --stdout "\"azimuth_deg\": (199\\.9|200\\.0)" -- solve ${CLI_DATA}/imu_static.csv --strapdown --axes RFU --latitude-deg 34.2 --longitude-deg 108.9 --from-s 600 --to-s 1800 --json)
meridian_cli_test(solve_strapdown_bias_sigma --json-key sigma_bias_arcsec --stdout "\"sigma_basis\": \"residuals [+] constant biases\"" -- solve ${CLI_DATA}/imu_static.csv --strapdown --axes RFU --latitude-deg 34.2 --from-s 600 --to-s 1800 --gyro-bias-sigma-dph 0.01 --accel-bias-sigma-ug 100 --json)
meridian_cli_test(solve_bias_sigma_single_axis --exit 1 --stderr "apply to --strapdown only" -- solve ${CLI_DATA}/four.csv --schedule four-position --latitude-deg 45 --accel-bias-sigma-ug 100)
# [log] in the scenario file carries the solve settings; a flag given on the command line wins.
meridian_cli_test(solve_log_table --stdout "\"azimuth_deg\": (199\\.9|200\\.0)" --stdout "\"samples_used\": 1200," --stdout "constant biases" -- solve ${CLI_DATA}/imu_static.csv --scenario ${CLI_DATA}/imu_log.toml --json)
meridian_cli_test(solve_log_table_flag_wins --stdout "\"samples_used\": 600," -- solve ${CLI_DATA}/imu_static.csv --scenario ${CLI_DATA}/imu_log.toml --to-s 1200 --json)
meridian_cli_test(solve_strapdown_bad_axes --exit 1 --stderr "--axes 'RFD'.*right-handed" -- solve ${CLI_DATA}/imu_static.csv --strapdown --axes RFD --latitude-deg 34.2)
meridian_cli_test(solve_bad_truncated --exit 1 --stderr "bad_truncated.csv:13: expected 3 fields, found 2" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_solve_bad1 --absent out.svg -- solve ${CLI_DATA}/bad_truncated.csv --schedule four-position --latitude-deg 45 --plot out.svg)
meridian_cli_test(solve_bad_text --exit 1 --stderr "bad_text.csv:13: column 'rate_rad_s': expected a finite number, got 'abc'" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_solve_bad2 --absent out.svg -- solve ${CLI_DATA}/bad_text.csv --schedule four-position --latitude-deg 45 --plot out.svg)
meridian_cli_test(solve_bad_nan --exit 1 --stderr "bad_nan.csv:13: column 'rate_rad_s'.*'nan'" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_solve_bad3 --absent out.svg -- solve ${CLI_DATA}/bad_nan.csv --schedule four-position --latitude-deg 45 --plot out.svg)
meridian_cli_test(solve_bad_backwards --exit 1 --stderr "bad_backwards.csv:13: time .* steps back" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_solve_bad4 --absent out.svg -- solve ${CLI_DATA}/bad_backwards.csv --schedule four-position --latitude-deg 45 --plot out.svg)
meridian_cli_test(solve_bad_repeat --exit 1 --stderr "bad_repeat.csv:13: time .* repeats" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_solve_bad5 --absent out.svg -- solve ${CLI_DATA}/bad_repeat.csv --schedule four-position --latitude-deg 45 --plot out.svg)
meridian_cli_test(solve_bad_gap --exit 1 --stderr "bad_gap.csv:13: gap in time" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_solve_bad6 --absent out.svg -- solve ${CLI_DATA}/bad_gap.csv --schedule four-position --latitude-deg 45 --plot out.svg)
meridian_cli_test(solve_bad_columns --exit 1 --stderr "bad_columns.csv: no column 'rate_rad_s'.*the log has: t_s, position, gyro" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_solve_bad7 --absent out.svg -- solve ${CLI_DATA}/bad_columns.csv --schedule four-position --latitude-deg 45 --plot out.svg)
meridian_cli_test(solve_bad_short --exit 1 --stderr "bad_short.csv:17: the log ends within its first position" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_solve_bad8 --absent out.svg -- solve ${CLI_DATA}/bad_short.csv --schedule four-position --latitude-deg 45 --plot out.svg)
# A live solve that ends before its input says why in flags (the library names the fields, report/solve_output.hpp).
meridian_cli_test(solve_follow_until_sigma_note --stderr "^meridian: finished: the 1 sigma reached --until-sigma-arcsec$"
  --stdout "\"sigma_arcsec\"" -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --follow --json --every-s 50 --until-sigma-arcsec 2000)
meridian_cli_test(solve_follow_max_duration_note --stderr "^meridian: finished: --max-duration-s of log time read$"
  --stdout "azimuth" -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --follow --every-s 100 --max-duration-s 600)
# Noise budget, Monte Carlo, noisy simulate
meridian_cli_test(budget_table --stdout "gauss_markov \\(production\\)" --stdout "report's own formula N T/16" --stdout "report's printed table value" --stdout "random total" -- budget ${CLI_DATA}/noise_mixed.toml)
meridian_cli_test(budget_json --json-key random_total_sigma_arcsec --json-key random_total_variance_arcsec2 --json-key components --json-key total_rss_arcsec -- budget ${CLI_DATA}/noise_mixed.toml --json)
meridian_cli_test(budget_bad_key --exit 1 --stderr "noise_bad_key.toml:7: key 'gyro.noise.gauss_markov.correlation_time_hours': unknown key" -- budget ${CLI_DATA}/noise_bad_key.toml)
meridian_cli_test(montecarlo_json --json-key trials --json-key seed --json-key error_mean_arcsec --json-key error_variance_arcsec2 --json-key error_variance_ci_arcsec2 --json-key random_total_variance_arcsec2 -- montecarlo ${CLI_DATA}/noise_mixed.toml --trials 200 --seed 3 --threads 2 --json)
meridian_cli_test(montecarlo_dwell_means_table --stdout "exact variance" --stdout "chi-square" -- montecarlo ${CLI_DATA}/noise_mixed.toml --trials 10000 --seed 3 --method dwell-means)
meridian_cli_test(montecarlo_bad_method --exit 2 --stderr "method" -- montecarlo ${CLI_DATA}/noise_mixed.toml --trials 10 --seed 1 --method fast)
meridian_cli_test(montecarlo_bad_key --exit 1 --stderr "noise_bad_key.toml:7: key 'gyro.noise.gauss_markov.correlation_time_hours'" -- montecarlo ${CLI_DATA}/noise_bad_key.toml --trials 10 --seed 1)
meridian_cli_test(simulate_noise_log --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_noise_log --exists noisy.csv --stdout "realised" --stdout "seed 11" -- simulate ${CLI_DATA}/noise_mixed.toml --seed 11 --log noisy.csv)
meridian_cli_test(simulate_noise_bad_key_no_log --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_noise_bad --exit 1 --stderr "noise_bad_key.toml:7" --absent noisy.csv -- simulate ${CLI_DATA}/noise_bad_key.toml --seed 11 --log noisy.csv)
meridian_cli_test(demo_noise_seed --stdout "e2  random drift .*realised.*seed 1972" --stdout "fixed seed 1972" -- demo)
# EOP, reductions, calibration
meridian_cli_test(eop_builtin_json --json-key xp_arcsec --json-key yp_arcsec --json-key ut1_utc_s --json-key predicted
  --stdout "\"xp_arcsec\": 0.076577" --stdout "\"kind\": \"finals2000A\"" -- eop builtin --at 2020-01-01T00:00:00Z --json)
meridian_cli_test(eop_table --stdout "x_p +\\+0.076609 arcsec" --stdout "predicted +no" -- eop ${PROJECT_SOURCE_DIR}/data/eop/eopc04_IAU2000.2019-2022 --at 2020-01-01T00:00:00Z)
meridian_cli_test(eop_predicted_warns --stderr "warning: .*predicted" --stdout "\"predicted\": true" -- eop builtin --at 2026-09-01T00:00:00Z --json)
meridian_cli_test(eop_outside_span --exit 1 --stderr "meridian: error: .*finals2000A.2018-2027: epoch 2030-01-01T00:00:00Z .* is outside" -- eop builtin --at 2030-01-01T00:00:00Z)
meridian_cli_test(eop_malformed_row --exit 1 --stderr "eop_malformed.txt:3: malformed finals2000A row: bytes 19-27" -- eop ${CLI_DATA}/eop_malformed.txt --at 2018-01-02T00:00:00Z)
meridian_cli_test(eop_wrong_kind --exit 1 --stderr "calibration.toml:1: not an IERS Earth orientation file" -- eop ${CLI_DATA}/calibration.toml --at 2020-01-01T00:00:00Z)
meridian_cli_test(eop_bad_epoch --exit 1 --stderr "--at.*2020-02-30.*no such day" -- eop builtin --at 2020-02-30T00:00:00Z)
meridian_cli_test(reduce_json --json-key azimuth_ctp_deg --json-key latitude_ctp_deg --json-key azimuth_geodetic_deg --json-key azimuth_grid_deg
  --json-key convergence_deg --json-key arc_to_chord_arcsec --stdout "\"grid\": \"UTM 19N\""
  -- reduce --azimuth-deg 30 --latitude-deg 45 --longitude-deg -71 --eop builtin --at 2020-01-01T00:00:00Z --xi-arcsec 3 --eta-arcsec -5
     --zenith-deg 88 --utm --target-latitude-deg 45.05 --target-longitude-deg -70.95 --json)
meridian_cli_test(reduce_fixed_pm --stdout "conventional pole +29.9999987" -- reduce --azimuth-deg 30 --latitude-deg 45 --longitude-deg -71 --xp-arcsec 0.1 --yp-arcsec 0.3)
meridian_cli_test(reduce_tm --json-key azimuth_grid_deg --stdout "\"grid\": \"TM lon0=-72 deg" -- reduce --azimuth-deg 30 --latitude-deg 45 --longitude-deg -71 --xp-arcsec 0 --yp-arcsec 0 --xi-arcsec 0 --eta-arcsec 0 --tm-lon0-deg -72 --json)
meridian_cli_test(reduce_no_polar_motion --exit 1 --stderr "--xp-arcsec.*polar motion is required" -- reduce --azimuth-deg 30 --latitude-deg 45 --longitude-deg -71)
meridian_cli_test(reduce_grid_needs_deflection --exit 1 --stderr "--utm.*needs the geodetic" -- reduce --azimuth-deg 30 --latitude-deg 45 --longitude-deg -71 --xp-arcsec 0.1 --yp-arcsec 0.3 --utm)
meridian_cli_test(reduce_both_sources --exit 1 --stderr "either --xp-arcsec" -- reduce --azimuth-deg 30 --latitude-deg 45 --longitude-deg -71 --xp-arcsec 0.1 --yp-arcsec 0.3 --eop builtin --at 2020-01-01)
meridian_cli_test(calibrate_json --json-key constant_arcsec --json-key std_error_arcsec --json-key chi2 --json-key residuals_arcsec -- calibrate ${CLI_DATA}/calibration.toml --json)
meridian_cli_test(calibrate_table --stdout "constant E +\\+[0-9.]+\" \\+- " -- calibrate ${CLI_DATA}/calibration.toml)
meridian_cli_test(calibrate_unknown_key --exit 1 --stderr "calibration_bad.toml:7: key .baseline.to_height_m.: unknown key" -- calibrate ${CLI_DATA}/calibration_bad.toml)
meridian_cli_test(simulate_eop_scenario --json-key budget -- simulate ${CLI_DATA}/scenario_eop.toml --json)
meridian_cli_test(simulate_eop_and_fixed --exit 1 --stderr "scenario_eop_both.toml:[0-9]+: key 'earth.epoch_utc': give either" -- simulate ${CLI_DATA}/scenario_eop_both.toml)
meridian_cli_test(simulate_eop_predicted_warns --stderr "warning: .*predicted" --json-key budget -- simulate ${CLI_DATA}/scenario_eop_predicted.toml --json)
meridian_cli_test(budget_sweep --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_sweep --exists sweep.csv --exists sweep.svg --stdout "dominant"
  -- budget ${CLI_DATA}/noisy.toml --sweep latitude_deg=0:80:20 --csv sweep.csv --plot sweep.svg)
meridian_cli_test(budget_sweep_json --json-key budgets --json-key sweep_key -- budget ${CLI_DATA}/noisy.toml --sweep schedule.dwell_s=30:600:30 --json)
meridian_cli_test(budget_sweep_bad --exit 1 --stderr "sweep key 'nokey' is not in the scenario" -- budget ${CLI_DATA}/noisy.toml --sweep nokey=1:2:1)
meridian_cli_test(budget_dominant --json-key dominant_term --json-key total_rss_arcsec -- budget ${CLI_DATA}/noisy.toml --json)
# Every example scenario runs: simulate, budget and a short Monte Carlo.
foreach(ex rhoades-production-45 rhoades-state-of-the-art-45 rhoades-future-45 fog-north-finder mems-north-finder high-latitude-70n)
  meridian_cli_test(example_${ex}_simulate --json-key error_arcsec -- simulate ${PROJECT_SOURCE_DIR}/examples/${ex}.toml --json)
  meridian_cli_test(example_${ex}_budget --json-key dominant_term -- budget ${PROJECT_SOURCE_DIR}/examples/${ex}.toml --json)
  meridian_cli_test(example_${ex}_montecarlo --json-key random_total_variance_arcsec2
    -- montecarlo ${PROJECT_SOURCE_DIR}/examples/${ex}.toml --trials 200 --seed 7 --method dwell-means --json)
endforeach()
# meridian allan: NBS14 published values (NIST SP 1065 Sec. 12), JSON, plot, noise block, bad input.
meridian_cli_test(allan_nbs14_table --stdout "9\\.122945e\\+01" --stdout "1\\.158082e\\+02" --stdout "8\\.595287e\\+01"
  --stdout "9\\.390379e\\+01" --stdout "8\\.635831e\\+01"
  -- allan ${CLI_DATA}/allan_nbs14.txt --time-column t --taus 1,2 --estimators adev,oadev,mdev,tdev,hdev,ohdev,totdev)
meridian_cli_test(allan_nbs14_1000_json --json-key channels --json-key notes --stdout "0\\.0324134"
  -- allan ${CLI_DATA}/allan_nbs14_1000.csv --sample-rate-hz 1 --taus decade --estimators oadev,mdev --json)
meridian_cli_test(allan_all_taus --stdout "^ +499 +499 +3 " -- allan ${CLI_DATA}/allan_nbs14_1000.csv --sample-rate-hz 1 --taus all)
meridian_cli_test(allan_plot_and_block --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_allan_out --exists p.svg --exists b.toml
  --absent p.svg.gp.tmp -- allan ${CLI_DATA}/allan_nbs14_1000.csv --sample-rate-hz 10 --unit deg/h --plot p.svg --noise-block b.toml)
meridian_cli_test(allan_bad_value --exit 1 --stderr "allan_bad_value\\.csv:6: column 'rate_dph': expected a finite number"
  --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_allan_bad --absent b.toml --absent p.svg
  -- allan ${CLI_DATA}/allan_bad_value.csv --time-column time_s --noise-block b.toml --plot p.svg)
meridian_cli_test(allan_gap --exit 1 --stderr "allan_gap\\.csv:6: column 'time_s': sampling is not uniform"
  -- allan ${CLI_DATA}/allan_gap.csv --time-column time_s)
meridian_cli_test(allan_missing_file --exit 1 --stderr "nope\\.csv: cannot open" -- allan nope.csv --sample-rate-hz 1)
meridian_cli_test(allan_bad_units --exit 1 --stderr "unit 'furlong/s' of column 'y'" -- allan ${CLI_DATA}/allan_nbs14_1000.csv --sample-rate-hz 1 --unit furlong/s)
meridian_cli_test(allan_no_interval --exit 1 --stderr "sample interval is unknown" -- allan ${CLI_DATA}/allan_nbs14_1000.csv)
meridian_cli_test(allan_bad_tau --exit 1 --stderr "tau 1\\.5 s is not a whole multiple" -- allan ${CLI_DATA}/allan_nbs14_1000.csv --sample-rate-hz 1 --taus 1.5)
# The library names the field (taus); the CLI maps it to its flag.
meridian_cli_test(allan_bad_tau_set --exit 1 --stderr "--taus 'log:0': 'log:K' needs an integer K"
  -- allan ${CLI_DATA}/allan_nbs14_1000.csv --sample-rate-hz 1 --taus log:0)
meridian_cli_test(allan_bad_estimator --exit 1 --stderr "unknown estimator 'avar'" -- allan ${CLI_DATA}/allan_nbs14_1000.csv --sample-rate-hz 1 --estimators oadev,avar)
meridian_cli_test(allan_no_header_columns --stdout "9\\.122945e\\+01" -- allan ${CLI_DATA}/allan_nbs14.txt --skip-lines 2 --no-header --names t,y --columns y --sample-rate-hz 1 --taus 1)
# A ROS CSV export (rostopic echo -p; tests/cli/data/ros_imu.csv, 200 rows at 100 Hz, epoch-ns
# stamps): its time column found by the header's spelling "%time" and by the name kept, "time"; the
# 10 ms interval shows the stamps read as time in ns. With ALL channels the time column, by any of its
# names or its number, is none of them.
meridian_cli_test(allan_ros_time_header --stdout "time from column 'time' \\(ns\\), tau0 = 0\\.01 s"
  -- allan ${CLI_DATA}/ros_imu.csv --columns field.angular_velocity.x --time-column %time --time-unit ns)
meridian_cli_test(allan_ros_time_kept_name --stdout "time from column 'time' \\(ns\\), tau0 = 0\\.01 s"
  -- allan ${CLI_DATA}/ros_imu.csv --columns field.angular_velocity.x --time-column time --time-unit ns)
meridian_cli_test(allan_ros_all_channels --stdout "\"column\": \"field\\.linear_acceleration\\.z\""
  --no-stdout "\"column\": \"time\"" --no-stdout "\"column\": \"field\\.header"
  -- allan ${CLI_DATA}/ros_imu.csv --columns ALL --time-column %time --time-unit ns --json)
meridian_cli_test(allan_all_channels_time_by_number --stdout "\"column\": \"field\\.angular_velocity\\.x\""
  --no-stdout "\"column\": \"time\"" -- allan ${CLI_DATA}/ros_imu.csv --columns ALL --time-column 1 --time-unit ns --json)
meridian_cli_test(allan_angle_input --stdout "9\\.122945e\\+01" --stdout "8\\.595287e\\+01" --stdout "rad/s"
  -- allan ${CLI_DATA}/allan_nbs14_phase.txt --input angle --sample-rate-hz 1 --taus 1,2)
meridian_cli_test(allan_angle_bad_units --exit 1 --stderr "angle data take rad, deg or arcsec"
  -- allan ${CLI_DATA}/allan_nbs14_phase.txt --input angle --unit deg/h --sample-rate-hz 1)
meridian_cli_test(solve_fixed_rate_whitespace --stdout "azimuth 0\\.00833333" -- solve ${CLI_DATA}/four_fixed_rate.txt --names position,rate --gyro-column rate --gyro-unit deg/h --time-column none --sample-rate-hz 10 --schedule four-position --latitude-deg 45)
meridian_cli_test(solve_g_unobservable --exit 1 --stderr "four.csv:82: k_sra_rad_s_per_m_s2, k_ira_rad_s_per_m_s2 not observable" -- solve ${CLI_DATA}/four.csv --schedule four-position --latitude-deg 45 --fit-g-sensitivity)
meridian_cli_test(solve_no_latitude --exit 1 --stderr "give the site latitude" -- solve ${CLI_DATA}/four.csv --schedule four-position)
meridian_cli_test(solve_strapdown_plot --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_solve_plot_sd --exists imu.svg -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --from-s 600 --to-s 1800 --plot imu.svg)
meridian_cli_test(solve_carousel --json-key angle_bins --stdout "\"azimuth_deg\": 69\\." --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_solve_car --exists car.svg -- solve ${CLI_DATA}/carousel.csv --carousel --latitude-deg 45 --json --plot car.svg)
# solve reports the reduction chain side by side when its inputs are given.
meridian_cli_test(solve_reductions --stdout "\"azimuth_ctp_deg\": (199|200)" --stdout "\"azimuth_geodetic_deg\": (199|200)"
  --stdout "\"azimuth_grid_deg\": (19|20)" --stdout "\"polar_motion_source\": \"fixed\""
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --axes RFU --latitude-deg 34.2 --longitude-deg 108.9 --from-s 600 --to-s 1800
     --xp-arcsec 0.2 --yp-arcsec 0.3 --xi-arcsec 3 --eta-arcsec -5 --utm --json)
meridian_cli_test(solve_reductions_eop --stdout "x_p .0.00..″, y_p .0.40..″ .eop." --stdout "azimuth, astronomic .conventional pole."
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --longitude-deg 108.9 --eop builtin --at 2024-05-01T00:00:00Z)
meridian_cli_test(solve_grid_needs_deflection --exit 1 --stderr "a grid azimuth needs the geodetic one"
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --longitude-deg 108.9 --xp-arcsec 0 --yp-arcsec 0 --utm)
# Hostile file names (quotes, backquotes, $( ), ;, newline, space, non-ASCII) for every written path
# and every plot title built from a log's name: the file is written or the run fails cleanly; no
# command ever runs and nothing is left behind.
add_test(NAME cli.hostile_file_names COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_names.sh ${CLI_DATA})
set_tests_properties(cli.hostile_file_names PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 600)
# MTOT, TTOT, HTOT, Theo1, MTIE, TIE rms, PDEV: SP 1065 p. 107 (MTOT 75.50203, TTOT 43.59112, HTOT = OHDEV 70.80607
# at tau = 1, white-FM bias-corrected), MTIE by hand from the printed phase (144.88888), PDEV(1) = ADEV(1).
meridian_cli_test(allan_total_table --stdout "7\\.550203e\\+01" --stdout "4\\.359112e\\+01" --stdout "7\\.080607e\\+01"
  --stdout "1\\.448889e\\+02" --stdout "^pdev \\(rad/s\\)" --stdout "^mtie \\(rad\\)" --stdout "^ttotdev \\(rad\\)"
  -- allan ${CLI_DATA}/allan_nbs14.txt --time-column t --taus 1,2 --estimators mtotdev,ttotdev,htotdev,theo1,mtie,tierms,pdev)
meridian_cli_test(allan_total_json --json-key channels --json-key notes --stdout "0\\.1075739"
  -- allan ${CLI_DATA}/allan_nbs14_1000.csv --sample-rate-hz 1 --estimators mtotdev,ttotdev,htotdev,theo1,mtie,tierms,pdev --json)
meridian_cli_test(allan_total_angle_plot --exit 1 --stderr "never\\.svg: nothing to plot"
  -- allan ${CLI_DATA}/allan_nbs14_1000.csv --sample-rate-hz 1 --estimators mtie,tierms --plot never.svg)
# North on a base that moves (docs/alignment.md): --method inertial|kalman, the heading history, the
# base-motion simulator's flags and its truth file, bad input.
meridian_cli_test(solve_alignment_kalman --json-key heading_deg --json-key heading_sigma_deg --json-key heading_interval_s
  --stdout "\"azimuth_deg\": (199\\.9|200\\.0)" --stdout "\"method\": \"strapdown-kalman\""
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --axes RFU --latitude-deg 34.2 --from-s 600 --to-s 1800 --method kalman
     --arw-dpsh 0.005 --vrw-m-s-sqrt-h 0.01 --heading-interval-s 60 --json)
meridian_cli_test(solve_alignment_inertial_table --stdout "strapdown-inertial" --stdout "azimuth (199\\.9|200\\.0)"
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --from-s 600 --to-s 1800 --method inertial --arw-dpsh 0.005 --vrw-m-s-sqrt-h 0.01)
meridian_cli_test(solve_alignment_static_heading --json-key heading_deg --stdout "\"method\": \"strapdown\""
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --from-s 600 --to-s 1800 --method static --json)
meridian_cli_test(solve_alignment_sigma_from_data --stdout "data: white noise measured on the record"
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --method kalman --json)
meridian_cli_test(solve_auto_still_is_static --stdout "method: still base: the 1-s block means of every channel"
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --from-s 600 --to-s 1800)
meridian_cli_test(solve_imu_grade --stdout "\"noise_model\": \"IMU grade navigation\""
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --imu-grade navigation --json)
# A noise figure out of range is named by its flag (the request checks the field).
meridian_cli_test(solve_noise_flag_named --exit 1 --stderr "--gm-tau-s -3: expected a finite value >= 0"
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --gm-sigma-dph 0.01 --gm-tau-s -3)
meridian_cli_test(solve_alignment_short --exit 1 --stderr "is 50.0 s long: the alignment needs at least 60 s"
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --method kalman --to-s 50 --arw-dpsh 0.005 --vrw-m-s-sqrt-h 0.01)
meridian_cli_test(solve_alignment_bad_method --exit 2 --stderr "ekf not in"
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --method ekf)
meridian_cli_test(solve_alignment_single_axis --exit 1 --stderr "--method applies to --strapdown only"
  -- solve ${CLI_DATA}/four.csv --schedule four-position --latitude-deg 45 --method kalman)
meridian_cli_test(simulate_imu_sway --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_sim_sway --exists sway.csv --exists sway.csv.truth.csv
  -- simulate-imu sway.csv --latitude-deg 34 --duration-s 120 --arw-dpsh 0.002 --vrw-m-s-sqrt-h 0.01 --sway-amplitude-deg 1 1 1
     --sway-period-s 5 6 7 --vibration-rate-psd-rad2-s2-hz 1e-7 --vibration-accel-psd-g2-hz 1e-7 --vibration-band-hz 2 20
     --bump-at-s 60 --bump-tilt-deg 0.5 0.3 0 --lever-arm-m 0.2 0.1 0.5 --seismic --seed 7)
meridian_cli_test(simulate_imu_sway_needs_period --exit 1 --stderr "needs --sway-period-s" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_sim_sway2
  --absent s.csv -- simulate-imu s.csv --latitude-deg 34 --no-noise --sway-amplitude-deg 1 1 1)
# The azimuth a surveyor uses: calibration written and applied, every reduced azimuth with its sigma.
meridian_cli_test(calibrate_write --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_cal_write --exists cal.toml
  --stdout "instrument constant \\+20\\.163\" ± 1\\.272\" \\(1 sigma: internal"
  -- calibrate ${CLI_DATA}/calibration.toml --write cal.toml)
meridian_cli_test(reduce_sigmas --json-key azimuth_ctp_sigma_arcsec --json-key azimuth_geodetic_sigma_arcsec --json-key azimuth_grid_sigma_arcsec
  --stdout "\"azimuth_ctp_sigma_arcsec\": 2\\.0000000" --stdout "\"sigma_arcsec\": 2\\.0,"
  -- reduce --azimuth-deg 30 --latitude-deg 45 --longitude-deg -71 --eop builtin --at 2020-01-01T00:00:00Z --xi-arcsec 3 --eta-arcsec -5
     --utm --azimuth-sigma-arcsec 2 --json)
meridian_cli_test(reduce_calibration --stdout "instrument constant E \\+1\\.5000\" ± 0\\.5000\" subtracted" --stdout "29\\.99958333 deg ± 2\\.0616\""
  -- reduce --azimuth-deg 30 --latitude-deg 45 --longitude-deg -71 --xp-arcsec 0 --yp-arcsec 0 --azimuth-sigma-arcsec 2
     --calibration ${CLI_DATA}/instrument_calibration.toml)
meridian_cli_test(solve_calibration --stdout "\"instrument_constant_arcsec\": 1\\.5" --stdout "instrument calibration"
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --longitude-deg 108.9 --from-s 600 --to-s 1800
     --xp-arcsec 0.2 --yp-arcsec 0.3 --xi-arcsec 3 --eta-arcsec -5 --xi-sigma-arcsec 1 --eta-sigma-arcsec 1 --utm
     --calibration ${CLI_DATA}/instrument_calibration.toml --json)
# Every command of every docs/*.md page runs as printed, in order, in a folder like a fresh clone
# (tests/cli/doc_commands.py states the convention the pages follow). README.md: below.
file(GLOB doc_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
foreach(page IN LISTS doc_pages)
  get_filename_component(page_name ${page} NAME_WE)
  add_test(NAME cli.doc_commands.${page_name}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/doc_commands.py ${PROJECT_SOURCE_DIR} ${page})
  set_tests_properties(cli.doc_commands.${page_name} PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 300)
endforeach()
# solve --plot for strapdown inertial|kalman: the heading against time with its 1-sigma band.
add_test(NAME cli.solve_kalman_plot COMMAND bash -c
  "d=$(mktemp -d) && trap 'rm -rf $d' EXIT && \"$MERIDIAN\" simulate-imu $d/imu.csv --latitude-deg 34 --heading-deg 200 --duration-s 120 --sample-rate-hz 50 --arw-dpsh 0.002 --vrw-m-s-sqrt-h 0.01 --sway-amplitude-deg 0.5 0.5 0 --sway-period-s 5 6 7 --seed 3 && \"$MERIDIAN\" solve $d/imu.csv --strapdown --latitude-deg 34 --method kalman --arw-dpsh 0.002 --vrw-m-s-sqrt-h 0.01 --plot $d/k.svg >/dev/null && grep -q 'heading (deg)' $d/k.svg && grep -q 'heading 1σ (arcsec)' $d/k.svg && \"$MERIDIAN\" solve $d/imu.csv --strapdown --latitude-deg 34 --method inertial --arw-dpsh 0.002 --vrw-m-s-sqrt-h 0.01 --plot $d/i.svg >/dev/null && grep -q 'heading (deg)' $d/i.svg")
set_tests_properties(cli.solve_kalman_plot PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 120)
# docs/disturbances.md: the degradation tables, from the commands printed there.
add_test(NAME cli.disturbance_tables COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_disturbance_tables.py
  ${PROJECT_SOURCE_DIR}/docs/disturbances.md ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.disturbance_tables PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 300)
# simulate-imu draws from the project's generator: the same seed gives the same bytes.
add_test(NAME cli.simulate_imu_deterministic COMMAND bash -c
  "d=$(mktemp -d) && trap 'rm -rf $d' EXIT && \"$MERIDIAN\" simulate-imu $d/a.csv --latitude-deg 45 --duration-s 5 --sample-rate-hz 10 --arw-dpsh 0.01 --vrw-m-s-sqrt-h 0.01 --gm-sigma-dph 0.01 --gm-tau-s 60 --seed 11 && \"$MERIDIAN\" simulate-imu $d/b.csv --latitude-deg 45 --duration-s 5 --sample-rate-hz 10 --arw-dpsh 0.01 --vrw-m-s-sqrt-h 0.01 --gm-sigma-dph 0.01 --gm-tau-s 60 --seed 11 && cmp $d/a.csv $d/b.csv && \"$MERIDIAN\" simulate-imu $d/c.csv --latitude-deg 45 --duration-s 5 --sample-rate-hz 10 --arw-dpsh 0.01 --vrw-m-s-sqrt-h 0.01 --gm-sigma-dph 0.01 --gm-tau-s 60 --seed 12 && ! cmp -s $d/a.csv $d/c.csv")
set_tests_properties(cli.simulate_imu_deterministic PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}")
# A plot interrupted by a signal leaves no private folder and no half-written picture.
add_test(NAME cli.plot_signal_cleanup COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/plot_signal_cleanup.sh ${CLI_DATA})
set_tests_properties(cli.plot_signal_cleanup PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 120)
# Warnings go to stderr, one line each with the one prefix "meridian: warning: ", never to stdout.
meridian_cli_test(warnings_solve_stderr --stderr "^meridian: warning: .*predicted \\(P\\) polar motion"
  --no-stderr "warning: meridian: warning" --no-stdout "warning"
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --longitude-deg 108.9 --from-s 600 --to-s 1800
     --eop builtin --at 2026-09-01T00:00:00Z)
meridian_cli_test(warnings_solve_json_stderr --stderr "^meridian: warning: .*predicted" --no-stderr "warning: meridian: warning"
  --stdout "\"warnings\": .$" --no-stdout "\"meridian: warning"
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --longitude-deg 108.9 --from-s 600 --to-s 1800
     --eop builtin --at 2026-09-01T00:00:00Z --json)
meridian_cli_test(warnings_reduce_stderr --stderr "^meridian: warning: .*predicted" --no-stderr "warning: meridian: warning"
  -- reduce --azimuth-deg 30 --latitude-deg 45 --longitude-deg -71 --eop builtin --at 2026-09-01T00:00:00Z)
meridian_cli_test(warnings_eop_stderr --stderr "^meridian: warning: .*predicted" --no-stderr "warning: meridian: warning"
  --no-stdout "warning" -- eop builtin --at 2026-09-01T00:00:00Z)
# No longitude given: none printed (null in JSON); a polar-motion reduction without it is refused.
meridian_cli_test(solve_no_longitude_table --stdout "^site: latitude 45\\.000000°;" --no-stdout "longitude"
  -- solve ${CLI_DATA}/four.csv --schedule four-position --latitude-deg 45)
meridian_cli_test(solve_no_longitude_json --stdout "\"longitude_deg\": null" -- solve ${CLI_DATA}/four.csv --schedule four-position --latitude-deg 45 --json)
meridian_cli_test(solve_longitude_table --stdout "^site: latitude 45\\.000000°, longitude 10\\.000000°"
  -- solve ${CLI_DATA}/four.csv --schedule four-position --latitude-deg 45 --longitude-deg 10)
meridian_cli_test(solve_polar_motion_needs_longitude --exit 1 --stderr "--longitude-deg: the polar-motion reduction needs the site's longitude"
  -- solve ${CLI_DATA}/four.csv --schedule four-position --latitude-deg 45 --xp-arcsec 0.1 --yp-arcsec 0.2)
# simulate-imu assumes no site and no noise: without them it refuses, naming what is required.
meridian_cli_test(simulate_imu_no_arguments --exit 1 --stderr "give the site latitude \\(--latitude-deg\\) and the sensor noise.*or --no-noise"
  --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_sim_imu_bare --absent out.csv -- simulate-imu out.csv)
meridian_cli_test(simulate_imu_no_noise_flag --exit 1 --stderr "give the site latitude" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_sim_imu_bare2
  --absent out.csv -- simulate-imu out.csv --latitude-deg 45 --duration-s 2)
meridian_cli_test(simulate_imu_noise_free --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_sim_imu_clean --exists out.csv
  -- simulate-imu out.csv --latitude-deg 45 --duration-s 2 --sample-rate-hz 10 --no-noise)
meridian_cli_test(simulate_imu_no_noise_contradiction --exit 1 --stderr "--no-noise contradicts" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_sim_imu_bad
  --absent out.csv -- simulate-imu out.csv --latitude-deg 45 --arw-dpsh 0.01 --no-noise)
# A misspelled required key: the hint names only the unknown key present, not the valid ones.
meridian_cli_test(simulate_misspelled_required_key --exit 1
  --stderr "bad_misspelled_latitude.toml:2: key 'site.latitude_deg': missing required key \\(a number\\). the table has unknown key\\(s\\) latitude_degs — misspelled\\?$"
  -- simulate ${CLI_DATA}/bad_misspelled_latitude.toml)
# Every command's table, --help and stderr is valid UTF-8 (tables pad and truncate by display width).
add_test(NAME cli.tables_utf8 COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_utf8_tables.py ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.tables_utf8 PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 300)
# docs/json.md is the schema of every command's --json (keys, types, nulls, version keys).
add_test(NAME cli.json_schema COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_json_schema.py ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.json_schema PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 300)
# Not applicable is null, never 0: strapdown has no chi-square, a noise-free run no realised e2.
meridian_cli_test(json_strapdown_chi2_null --stdout "\"chi2\": null" --stdout "\"dof\": null" --stdout "\"positions\": null"
  --stdout "\"schema_version\": 1" --stdout "\"meridian_version\": \"[0-9]+\\.[0-9]+\\.[0-9]+\""
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --latitude-deg 34.2 --from-s 600 --to-s 1800 --json)
meridian_cli_test(json_simulate_no_noise_e2_null --stdout "\"e2_arcsec\": null" --stdout "\"seed\": null"
  --stdout "\"deterministic_first_order_arcsec\"" -- simulate ${CLI_DATA}/noise_mixed.toml --no-noise --json)
meridian_cli_test(json_reduce_no_grid_null --stdout "\"grid\": null" --stdout "\"eop\": null" --stdout "\"warnings\": \\[\\]"
  -- reduce --azimuth-deg 30 --latitude-deg 45 --longitude-deg -71 --xp-arcsec 0.1 --yp-arcsec 0.3 --json)
# meridian help [CMD] and --version; bash and zsh completion and the man page, generated from the CLI definition.
meridian_cli_test(help_lists_subcommands --stdout "^Usage: meridian \\[OPTIONS\\] SUBCOMMAND" --stdout "^  simulate-imu " --stdout "^  completion "
  -- help)
meridian_cli_test(help_subcommand --stdout "^Usage: meridian solve \\[OPTIONS\\] log" --stdout "--strapdown" -- help solve)
meridian_cli_test(help_unknown_subcommand --exit 2 --stderr "unknown subcommand 'nope'.*completion" -- help nope)
add_test(NAME cli.completion_and_man COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_completion.sh)
set_tests_properties(cli.completion_and_man PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 300)
# README.md: its command table is `meridian --help`'s, its exit statuses the man page's, its
# dependencies scripts/setup.sh's; every command runs as printed, the walk-through's numbers hold
# their physics (tests/cli/check_readme_commands.py).
add_test(NAME cli.readme_walkthrough COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_readme_commands.py ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.readme_walkthrough PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 300)
# Every plot read as a person reads it (tests/cli/check_plots.py): axis labels with units, legend
# names, fitted values against the noise put in, none of the broken strings, the one palette and
# font, --taus all under 1 MB, reproduce's PNGs and default folder. Skipped without gnuplot.
add_test(NAME cli.plots_readable COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_plots.py ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.plots_readable PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 300 SKIP_RETURN_CODE 77)
# simulate-imu: per-axis sensor errors and the --noise file in the truth header, solve reading the
# record, the progress line on a terminal only, and no file left by a killed or refused run.
add_test(NAME cli.simulate_imu_errors_and_streaming COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_simulate_imu.sh)
set_tests_properties(cli.simulate_imu_errors_and_streaming PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 300)
# The README's "characterising a gyro" example: simulate-imu's six-channel increment log through
# allan --columns ALL, every injected parameter inside its 99 % interval; the same on a ROS CSV
# export, a .npy and a gzip file (tests/cli/check_characterise_imu.py).
add_test(NAME cli.characterise_imu COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_characterise_imu.py)
set_tests_properties(cli.characterise_imu PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 300)
# The default strapdown command on a swaying, vibrating, bumped base: within 3 sigma of the truth, its
# sigma from the data at most 2x the filter's with the true noise model (tests/cli/check_default_strapdown.py).
add_test(NAME cli.default_strapdown_motion COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_default_strapdown.py)
set_tests_properties(cli.default_strapdown_motion PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 300)
# The second hostile corpus. A log read from a pipe (bash's <(cat f)) loses no byte: the format is sniffed from the reader's own buffer.
add_test(NAME cli.allan_from_pipe COMMAND bash -c
  "a=$(\"$MERIDIAN\" allan <(tail -n +2 ${CLI_DATA}/allan_nbs14_1000.csv) --no-header --sample-rate-hz 10 --json) && b=$(\"$MERIDIAN\" allan <(cat ${CLI_DATA}/allan_nbs14_1000.csv) --sample-rate-hz 10 --json) && c=$(\"$MERIDIAN\" allan <(gzip -c ${CLI_DATA}/allan_nbs14_1000.csv) --sample-rate-hz 10 --json) && grep -q '\"samples\": 1000,' <<<\"$a\" && grep -q '\"samples\": 1000,' <<<\"$b\" && grep -q '\"samples\": 1000,' <<<\"$c\" && grep -q 'gzip text' <<<\"$c\"")
set_tests_properties(cli.allan_from_pipe PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}")
# A command's outputs commit together or not at all: a plot that fails leaves no other output.
meridian_cli_test(budget_csv_plot_fails --exit 1 --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_group1 --absent sweep.csv
  -- budget ${CLI_DATA}/noisy.toml --sweep latitude_deg=0:80:20 --csv sweep.csv --plot /nonexistent/sweep.svg)
meridian_cli_test(allan_block_plot_fails --exit 1 --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_group2 --absent b.toml
  -- allan ${CLI_DATA}/allan_nbs14_1000.csv --sample-rate-hz 10 --unit deg/h --plot /nonexistent/p.svg --noise-block b.toml)
meridian_cli_test(simulate_imu_same_output_twice --exit 1 --stderr "the same file" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_group3
  --absent out.csv -- simulate-imu out.csv --truth out.csv --latitude-deg 34 --no-noise --duration-s 10 --sample-rate-hz 10 --lever-arm-m 0.1 0 0)
# simulate-imu: bounded and in its domain (the library's checks, named by field).
meridian_cli_test(simulate_imu_unbounded --exit 1 --stderr "samples .*of text.*the limit is 1e\\+08" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_simb1
  --absent o.csv -- simulate-imu o.csv --latitude-deg 34 --no-noise --duration-s 1e12)
# A library error about a request field (SimulateImuRequest) names the flag of that field.
meridian_cli_test(simulate_imu_field_named_as_flag --exit 1 --stderr "--gm-sigma-dph needs --gm-tau-s > 0" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_simb3
  --absent o.csv -- simulate-imu o.csv --latitude-deg 34 --gm-sigma-dph 0.01 --duration-s 10)
meridian_cli_test(simulate_imu_accel_bias_count --exit 1 --stderr "--accel-bias-ug takes one value \\(all axes\\) or three" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_simb4
  --absent o.csv -- simulate-imu o.csv --latitude-deg 34 --no-noise --accel-bias-ug 1 2 --duration-s 10)
meridian_cli_test(simulate_imu_latitude_91 --exit 1 --stderr "latitude_deg 91" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_simb2
  --absent o.csv -- simulate-imu o.csv --latitude-deg 91 --no-noise --duration-s 10)
# --json never prints a null result: the Kalman noise flags have plausible ranges.
meridian_cli_test(solve_kalman_arw_absurd --exit 1 --stderr "arw.*expected a 1-sigma value in \\[0, 100\\]"
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --method kalman --axes RFU --latitude-deg 34.2 --arw-dpsh 1e300 --json)
meridian_cli_test(solve_kalman_vrw_absurd --exit 1 --stderr "vrw.*expected a 1-sigma value in \\[0, 100\\]"
  -- solve ${CLI_DATA}/imu_static.csv --strapdown --method kalman --axes RFU --latitude-deg 34.2 --vrw-m-s-sqrt-h 1e300 --json)
meridian_cli_test(design_scenario_plot_fails --exit 1 --stderr "/nonexistent/p.svg" --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_group4 --absent w.toml
  -- design ${CLI_DATA}/noisy.toml --target-arcsec 300 --optimize --write-scenario w.toml --plot /nonexistent/p.svg)
# meridian solve --follow (docs/live.md): a log read as it is written; each case a few seconds
# (tests/cli/check_live.py).
foreach(case strapdown indexed carousel until_sigma appended signal malformed stdin_batch records)
  add_test(NAME cli.live_${case} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_live.py ${case})
  set_tests_properties(cli.live_${case} PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 60)
endforeach()
meridian_cli_test(solve_live_flags_need_follow --exit 2 --stderr "--every-s requires --follow"
  -- solve ${CLI_DATA}/four.csv --schedule four-position --latitude-deg 45 --every-s 5)
# A file that is not a calibration: the error names the file and the missing table, no flag of the CLI.
meridian_cli_test(reduce_not_a_calibration --exit 1 --stderr "imu_log.toml: key 'calibration': missing table \\[calibration\\]: not a calibration file"
  -- reduce --azimuth-deg 10 --latitude-deg 45 --longitude-deg 0 --xp-arcsec 0 --yp-arcsec 0 --calibration ${CLI_DATA}/imu_log.toml)
# solve's --rrw-dph-per-sqrt-h and its earlier name --rrw-dph-sqrt-h: the same option, the same JSON.
add_test(NAME cli.solve_rrw_names COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_rrw_names.sh ${CLI_DATA})
set_tests_properties(cli.solve_rrw_names PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 120)
