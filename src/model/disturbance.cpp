// Disturbance spectra of the platform (model/disturbance.hpp; docs/disturbances.md).
#include "meridian/model/disturbance.hpp"

#include <algorithm>
#include <cmath>

namespace meridian::inline model {

namespace {
// Peterson (1993), USGS Open-File Report 93-322, NLNM: PSD = A + B log10(T) dB for P[i] <= T < P[i+1].
constexpr std::array<double, 22> kNlnmP{0.10,   0.17,   0.40,   0.80,   1.24,     2.40,     4.30,  5.00,
                                        6.00,   10.00,  12.00,  15.60,  21.90,    31.60,    45.00, 70.00,
                                        101.00, 154.00, 328.00, 600.00, 10000.00, 100000.00};
constexpr std::array<double, 21> kNlnmA{-162.36, -166.70, -170.00, -166.40, -168.60, -159.98, -141.10,
                                        -71.36,  -97.26,  -132.18, -205.27, -37.65,  -114.37, -160.58,
                                        -187.50, -216.47, -185.00, -168.34, -217.43, -258.28, -346.88};
constexpr std::array<double, 21> kNlnmB{5.64,   0.00,   -8.30,  28.90, 52.48,   29.81,  0.00,
                                        -99.77, -66.49, -31.57, 36.16, -104.33, -47.10, -16.28,
                                        0.00,   15.70,  0.00,   -7.61, 11.90,   26.60,  48.75};
}  // namespace

double nlnm_db(double T) {
  T = std::clamp(T, kNlnmP.front(), kNlnmP.back() * (1 - 1e-12));
  std::size_t i = 0;
  while (i + 1 < kNlnmA.size() && T >= kNlnmP[i + 1]) ++i;
  return kNlnmA[i] + kNlnmB[i] * std::log10(T);
}

double seismic_tilt_psd(const SeismicTilt& s, double f, double g) {
  if (!(f > 0)) return 0.0;
  if (s.spectrum == SeismicSpectrum::nlnm)  // tilt theta reads as horizontal acceleration g theta
    return std::pow(10.0, (nlnm_db(1.0 / f) + s.db_above_nlnm) / 10.0) / (g * g);
  const auto& F = s.table_f_hz;
  const auto& S = s.table_psd_rad2_hz;
  if (F.empty() || f < F.front() || f > F.back()) return 0.0;
  if (F.size() == 1) return S.front();
  const std::size_t i = std::min<std::size_t>(
      F.size() - 2, static_cast<std::size_t>(std::upper_bound(F.begin(), F.end(), f) - F.begin()) - 1);
  if (!(S[i] > 0) || !(S[i + 1] > 0)) {  // a zero end: linear in f (log of zero is undefined)
    const double u = (f - F[i]) / (F[i + 1] - F[i]);
    return S[i] + u * (S[i + 1] - S[i]);
  }
  const double u = std::log(f / F[i]) / std::log(F[i + 1] / F[i]);  // linear in log f, log S
  return S[i] * std::pow(S[i + 1] / S[i], u);
}

}  // namespace meridian::inline model
