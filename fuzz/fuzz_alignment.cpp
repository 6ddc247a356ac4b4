// The strapdown solvers on small records (solve/alignment.hpp, solve/strapdown.hpp): the first
// bytes choose the method, latitude, rate, noise model and a disturbance scale; the rest are the
// increments as int16 deviations about a still record's (the Earth rate and gravity at a heading),
// so that most inputs reach the fits, the tests and the filter rather than the first check. Any
// outcome but a solution or meridian::Error (a crash, a sanitizer report, a hang) is a defect.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/io/imu_record.hpp"
#include "meridian/model/noise_model.hpp"
#include "meridian/solve/alignment.hpp"

namespace u = meridian::units;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 6) return 0;
  const int method = data[0] % 4;
  const double lat = (double(data[1]) - 128.0) * 0.7 * u::deg;  // +-89.6 deg, sometimes past the bound
  const double rates[] = {5.0, 10.0, 20.0, 100.0};
  const double dt = 1.0 / rates[data[2] % 4];
  const bool model = data[3] & 1, tilt = data[3] & 2, exclude = data[3] & 4;
  const double scale = std::ldexp(1.0, (data[3] >> 3) % 32 - 8);  // 2^-8 .. 2^23 times the noise step
  const double heading = double(data[4]) / 256.0 * 2.0 * M_PI;
  meridian::ImuRecord rec;
  rec.dt_s = dt;
  rec.axes = "FRD";
  const double W = u::earth_rate, g = 9.8;
  // A still, level record at this heading (FRD): w_b = (W cos L cos psi, -W cos L sin psi, -W sin L).
  const double w0[3] = {W * std::cos(lat) * std::cos(heading), -W * std::cos(lat) * std::sin(heading),
                        -W * std::sin(lat)};
  const double f0[3] = {0, 0, -g};
  for (std::size_t i = 5; i + 12 <= size && rec.increments.size() < 4000; i += 12) {
    std::array<double, 6> r{};
    for (int c = 0; c < 6; ++c) {
      std::int16_t v;
      std::memcpy(&v, data + i + 2 * c, 2);
      r[c] = c < 3 ? (w0[c] + scale * 1e-9 * v) * dt : (f0[c - 3] + scale * 1e-6 * v) * dt;
    }
    rec.increments.push_back(r);
  }
  // Short records reach the solvers: repeat the pattern to 70 s when it is shorter.
  const std::size_t n = rec.increments.size();
  if (n == 0) return 0;
  while (double(rec.increments.size()) * dt < 70.0) rec.increments.push_back(rec.increments[rec.increments.size() % n]);
  meridian::StrapdownConfig sc;
  sc.latitude_rad = lat;
  sc.axes = "FRD";
  sc.gravity_m_s2 = g;
  sc.compensate_tilt_rate = tilt;
  sc.exclude_disturbed = exclude;
  if (model) {
    sc.gyro_noise_model = meridian::white_gauss_markov_rrw_model(1e-6, 0, 0, 0);
    sc.vrw_m_s_sqrt_s = 1e-4;
  }
  meridian::AlignmentOptions o;
  o.method = static_cast<meridian::AlignmentMethod>(method);
  try {
    const meridian::AlignmentSolution s = meridian::align_record(rec, sc, o);
    (void)s.azimuth.azimuth_rad;
  } catch (const meridian::Error&) {
  }
  return 0;
}
