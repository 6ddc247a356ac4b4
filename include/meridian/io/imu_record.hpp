#pragma once
/// \file imu_record.hpp
/// A strapdown IMU record in memory: what a solver reads (beside io/log.hpp's LogSample, which is
/// one row of a log on disk) and what the simulators write (sim/imu_motion.hpp).

#include <array>
#include <string>
#include <vector>

#include "meridian/io/log.hpp"

namespace meridian::inline io {

/// Increments in the written axes: row i covers [t0 + i dt, t0 + (i+1) dt]:
/// dtheta_x, dtheta_y, dtheta_z (rad), dv_x, dv_y, dv_z (m/s).
struct ImuRecord {
  double dt_s = 0.01;        ///< sample interval (s)
  double t0_s = 0.0;         ///< start of the first interval (s)
  std::string axes = "RFU";  ///< body axes of x y z (core/frames.hpp, frd_R_body)
  std::vector<std::array<double, 6>> increments;
};

/// Row i of the record as a log row reads (io/log.hpp): mean rate and specific force over the
/// interval, stamped at its end (the increment convention), line i + 1.
inline LogSample imu_record_sample(const ImuRecord& rec, std::size_t i) {
  LogSample s;
  s.dt_s = rec.dt_s;
  s.t_mid_s = rec.t0_s + (double(i) + 0.5) * rec.dt_s;
  s.t_s = s.t_mid_s + 0.5 * rec.dt_s;
  for (int k = 0; k < 3; ++k) {
    s.gyro_rad_s[k] = rec.increments[i][k] / rec.dt_s;
    s.accel_m_s2[k] = rec.increments[i][3 + k] / rec.dt_s;
  }
  s.line = static_cast<long>(i) + 1;
  return s;
}

}  // namespace meridian::inline io
