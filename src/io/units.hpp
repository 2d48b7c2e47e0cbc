#pragma once
// Physical quantities in config files: a plain number is SI; a string carries a unit ("2 cm", "14 MPa").
#include <optional>
#include <string>
#include <string_view>

namespace talus::io {

enum class Dim {
  kNone,         // dimensionless number
  kFraction,     // dimensionless, "20 %" allowed
  kLength,       // m
  kArea,         // m^2
  kPressure,     // Pa
  kForce,        // N
  kDensity,      // kg/m^3
  kStiffness,    // N/m
  kTime,         // s
  kStrainRate,   // 1/s
  kAngle,        // rad
  kAcceleration  // m/s^2
};

// The SI unit of a dimension, as written in messages and in config.resolved.toml comments.
const char* si_unit(Dim dim);
// Units accepted for a dimension, for the "expected ..." part of an error message.
std::string accepted_units(Dim dim);
// Parses "<number> <unit>" (whitespace optional) into SI. Returns nullopt and sets *why on failure.
std::optional<double> parse_quantity(std::string_view text, Dim dim, std::string* why);

}  // namespace talus::io
