// The strapdown IMU record writer: the library's SimulateImuRequest (sim/imu_request.hpp), field
// for field, as `meridian simulate-imu` fills it; python/meridian/_api.py simulate_imu maps its
// keyword arguments onto it. The request turns the units of the field names into SI.
#include "bindings.hpp"
#include "meridian/sim/imu_request.hpp"

namespace meridian::python {

namespace {

void simulate_released(const SimulateImuRequest& q) {
  py::gil_scoped_release release;
  simulate_imu(q);
}

// The request's fields under their own names (units in the names; per-axis fields are lists).
void bind_request(py::module_& m) {
  using Q = SimulateImuRequest;
  py::class_<Q>(m, "SimulateImuRequest")
      .def(py::init<>())
      .def_readwrite("output", &Q::output)
      .def_readwrite("truth", &Q::truth)
      .def_readwrite("latitude_deg", &Q::latitude_deg)
      .def_readwrite("longitude_deg", &Q::longitude_deg)
      .def_readwrite("height_m", &Q::height_m)
      .def_readwrite("heading_deg", &Q::heading_deg)
      .def_readwrite("pitch_deg", &Q::pitch_deg)
      .def_readwrite("roll_deg", &Q::roll_deg)
      .def_readwrite("pitch_rate_arcsec_per_h", &Q::pitch_rate_arcsec_per_h)
      .def_readwrite("roll_rate_arcsec_per_h", &Q::roll_rate_arcsec_per_h)
      .def_readwrite("axes", &Q::axes)
      .def_readwrite("duration_s", &Q::duration_s)
      .def_readwrite("sample_rate_hz", &Q::sample_rate_hz)
      .def_readwrite("seed", &Q::seed)
      .def_readwrite("noise_file", &Q::noise_file)
      .def_readwrite("imu_grade", &Q::imu_grade)
      .def_readwrite("no_noise", &Q::no_noise)
      .def_readwrite("arw_dpsh", &Q::arw_dpsh)
      .def_readwrite("bias_instability_dph", &Q::bias_instability_dph)
      .def_readwrite("bias_instability_tau_s", &Q::bias_instability_tau_s)
      .def_readwrite("rrw_dph_per_sqrt_h", &Q::rrw_dph_per_sqrt_h)
      .def_readwrite("gm_sigma_dph", &Q::gm_sigma_dph)
      .def_readwrite("gm_tau_s", &Q::gm_tau_s)
      .def_readwrite("angle_quantum_arcsec", &Q::angle_quantum_arcsec)
      .def_readwrite("bias_dph", &Q::bias_dph)
      .def_readwrite("scale_factor_error_ppm", &Q::scale_factor_error_ppm)
      .def_readwrite("misalignment_arcsec", &Q::misalignment_arcsec)
      .def_readwrite("vrw_m_s_sqrt_h", &Q::vrw_m_s_sqrt_h)
      .def_readwrite("accel_bias_instability_ug", &Q::accel_bias_instability_ug)
      .def_readwrite("accel_bias_instability_tau_s", &Q::accel_bias_instability_tau_s)
      .def_readwrite("accel_random_walk_ug_per_sqrt_h", &Q::accel_random_walk_ug_per_sqrt_h)
      .def_readwrite("velocity_quantum_m_s", &Q::velocity_quantum_m_s)
      .def_readwrite("accel_bias_ug", &Q::accel_bias_ug)
      .def_readwrite("accel_scale_factor_error_ppm", &Q::accel_scale_factor_error_ppm)
      .def_readwrite("accel_misalignment_arcsec", &Q::accel_misalignment_arcsec)
      .def_readwrite("sway_amplitude_deg", &Q::sway_amplitude_deg)
      .def_readwrite("sway_period_s", &Q::sway_period_s)
      .def_readwrite("vibration_rate_psd_rad2_s2_hz", &Q::vibration_rate_psd_rad2_s2_hz)
      .def_readwrite("vibration_accel_psd_g2_hz", &Q::vibration_accel_psd_g2_hz)
      .def_readwrite("vibration_band_hz", &Q::vibration_band_hz)
      .def_readwrite("bump_at_s", &Q::bump_at_s)
      .def_readwrite("bump_tilt_deg", &Q::bump_tilt_deg)
      .def_readwrite("bump_relax_s", &Q::bump_relax_s)
      .def_readwrite("lever_arm_m", &Q::lever_arm_m)
      .def_readwrite("seismic", &Q::seismic)
      .def_readwrite("seismic_db_above_nlnm", &Q::seismic_db_above_nlnm);
}

}  // namespace

void bind_simulate_imu(py::module_& m) {
  using Q = SimulateImuRequest;
  bind_request(m);
  m.def("_simulate_imu", &simulate_released, py::arg("request"),
        "Writes the record (and, with base motion, its truth file) of a SimulateImuRequest (GIL released).");
  // The earlier positional form (a static base, white gyro noise only): the same request, with a
  // zero ARW stated as a noise-free record.
  m.def(
      "_simulate_imu_log",
      [](const std::string& path, double latitude_deg, double heading_deg, double pitch_deg, double roll_deg,
         double duration_s, double sample_rate_hz, double arw_dpsh, const std::string& axes, unsigned long long seed) {
        Q q;
        q.output = path;
        q.latitude_deg = latitude_deg;
        q.heading_deg = heading_deg;
        q.pitch_deg = pitch_deg;
        q.roll_deg = roll_deg;
        q.duration_s = duration_s;
        q.sample_rate_hz = sample_rate_hz;
        if (arw_dpsh != 0)
          q.arw_dpsh = {arw_dpsh};
        else
          q.no_noise = true;
        q.axes = axes;
        q.seed = seed;
        simulate_released(q);
      },
      py::arg("path"), py::arg("latitude_deg"), py::arg("heading_deg"), py::arg("pitch_deg"), py::arg("roll_deg"),
      py::arg("duration_s"), py::arg("sample_rate_hz"), py::arg("arw_dpsh"), py::arg("axes"), py::arg("seed"));
}

}  // namespace meridian::python
