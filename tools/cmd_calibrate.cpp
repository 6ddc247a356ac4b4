// meridian calibrate: flags -> calibrate_file (geodesy/calibration.hpp) -> print: the instrument constant of a gyro from repeated azimuths of a known baseline.
#include "commands.hpp"
#include "meridian/geodesy/calibration.hpp"
#include "meridian/report/geodesy_report.hpp"

namespace meridian::cli {

Runner register_calibrate(CLI::App& app, FieldFlags&) {
  auto* cmd =
      app.add_subcommand("calibrate", "Estimate a gyro's instrument constant from azimuths of a known baseline");
  struct Opts {
    std::string file;
    bool json = false;
    std::string write;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("file", o->file,
                  "calibration file (TOML: [baseline], optional [reduction], [[observation]]; docs/geodesy.md)")
      ->required();
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->add_option("--write", o->write,
                  "write the calibration (constant, its headline sigma, baseline, epoch) as TOML, for "
                  "solve/reduce --calibration");
  return [o]() {
    std::cout << calibration_output(calibrate_file(o->file, o->write), o->file, o->write, o->json);
    return 0;
  };
}

}  // namespace meridian::cli
