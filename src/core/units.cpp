// The one table of unit names (units.hpp); the constants themselves are header-only.
#include "meridian/core/units.hpp"

#include <array>

namespace meridian::inline core::units {
static_assert(meru > 7.29e-8 && meru < 7.30e-8, "1 meru = Omega/1000");
static_assert(deg_per_sqrt_h * 60.0 == deg, "1 deg/sqrt(h) = 1/60 deg/sqrt(s)");

namespace {

struct UnitEntry {
  UnitKind kind;
  std::string_view name;
  double factor;
  bool canonical;               // listed in messages (aliases and urad are not)
  std::string_view integrated;  // rate units: the angle unit they integrate to
};

constexpr std::array<UnitEntry, 25> kUnits{{
    {UnitKind::rate, "rad/s", rad / s, true, "rad"},
    {UnitKind::rate, "deg/h", deg_per_h, true, "deg"},
    {UnitKind::rate, "deg/s", deg / s, true, "deg"},
    {UnitKind::rate, "arcsec/s", arcsec / s, true, "arcsec"},
    {UnitKind::rate, "arcsec/h", arcsec_per_h, true, "arcsec"},
    {UnitKind::rate, "rad_s", rad / s, false, "rad"},
    {UnitKind::rate, "deg_h", deg_per_h, false, "deg"},
    {UnitKind::rate, "dph", deg_per_h, false, "deg"},
    {UnitKind::rate, "meru", meru, true, "rad"},
    {UnitKind::rate, "dps", deg / s, false, "deg"},
    {UnitKind::rate, "deg_s", deg / s, false, "deg"},
    {UnitKind::angle, "rad", rad, true, ""},
    {UnitKind::angle, "deg", deg, true, ""},
    {UnitKind::angle, "arcsec", arcsec, true, ""},
    {UnitKind::angle, "urad", 1e-6 * rad, false, ""},  // tiltmeters; accepted, not listed
    {UnitKind::accel, "m/s^2", 1.0, true, ""},
    {UnitKind::accel, "g", g0, true, ""},
    {UnitKind::accel, "ug", 1e-6 * g0, true, ""},
    {UnitKind::accel, "mg", 1e-3 * g0, true, ""},
    {UnitKind::accel, "µg", 1e-6 * g0, false, ""},
    {UnitKind::accel, "m/s²", 1.0, false, ""},
    {UnitKind::accel, "m_s2", 1.0, false, ""},
    {UnitKind::accel, "mps2", 1.0, false, ""},
    {UnitKind::velocity, "m/s", 1.0, true, ""},
    {UnitKind::velocity, "m_s", 1.0, false, ""},
}};

}  // namespace

std::optional<double> unit_factor(UnitKind kind, std::string_view name) {
  for (const auto& e : kUnits)
    if (e.kind == kind && e.name == name) return e.factor;
  return std::nullopt;
}

std::string unit_names(UnitKind kind) {
  std::string out, last;
  for (const auto& e : kUnits) {
    if (e.kind != kind || !e.canonical) continue;
    if (!last.empty()) out += (out.empty() ? "" : ", ") + last;
    last = std::string(e.name);
  }
  return out.empty() ? last : out + " or " + last;
}

std::string_view integrated_angle_unit(std::string_view rate_name) {
  for (const auto& e : kUnits)
    if (e.kind == UnitKind::rate && e.name == rate_name) return e.integrated;
  return "";
}

}  // namespace meridian::inline core::units
