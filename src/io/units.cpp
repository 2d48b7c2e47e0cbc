#include "io/units.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace talus::io {
namespace {

struct Unit {
  const char* name;
  double to_si;
};

const std::vector<Unit>& units_of(Dim dim) {
  static const std::vector<Unit> none{};
  static const std::vector<Unit> fraction{{"%", 0.01}};
  static const std::vector<Unit> length{{"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}, {"um", 1e-6}, {"km", 1e3}};
  static const std::vector<Unit> area{{"m2", 1.0},    {"m^2", 1.0},  {"cm2", 1e-4},
                                      {"cm^2", 1e-4}, {"mm2", 1e-6}, {"mm^2", 1e-6}};
  static const std::vector<Unit> pressure{{"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}, {"GPa", 1e9}};
  static const std::vector<Unit> force{{"N", 1.0}, {"kN", 1e3}, {"MN", 1e6}};
  static const std::vector<Unit> density{{"kg/m3", 1.0},  {"kg/m^3", 1.0}, {"g/cm3", 1e3},
                                         {"g/cm^3", 1e3}, {"t/m3", 1e3},   {"t/m^3", 1e3}};
  static const std::vector<Unit> stiffness{{"N/m", 1.0}, {"kN/m", 1e3}, {"MN/m", 1e6}, {"N/mm", 1e3}};
  static const std::vector<Unit> time{{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"min", 60.0}, {"h", 3600.0}};
  static const std::vector<Unit> rate{{"1/s", 1.0}, {"/s", 1.0}, {"%/s", 0.01}, {"1/min", 1.0 / 60.0}};
  static const std::vector<Unit> angle{{"rad", 1.0}, {"deg", M_PI / 180.0}};
  static const std::vector<Unit> accel{{"m/s2", 1.0}, {"m/s^2", 1.0}, {"g", 9.80665}};
  switch (dim) {
    case Dim::kNone:
      return none;
    case Dim::kFraction:
      return fraction;
    case Dim::kLength:
      return length;
    case Dim::kArea:
      return area;
    case Dim::kPressure:
      return pressure;
    case Dim::kForce:
      return force;
    case Dim::kDensity:
      return density;
    case Dim::kStiffness:
      return stiffness;
    case Dim::kTime:
      return time;
    case Dim::kStrainRate:
      return rate;
    case Dim::kAngle:
      return angle;
    case Dim::kAcceleration:
      return accel;
  }
  return none;
}

}  // namespace

const char* si_unit(Dim dim) {
  switch (dim) {
    case Dim::kNone:
      return "";
    case Dim::kFraction:
      return "";
    case Dim::kLength:
      return "m";
    case Dim::kArea:
      return "m^2";
    case Dim::kPressure:
      return "Pa";
    case Dim::kForce:
      return "N";
    case Dim::kDensity:
      return "kg/m^3";
    case Dim::kStiffness:
      return "N/m";
    case Dim::kTime:
      return "s";
    case Dim::kStrainRate:
      return "1/s";
    case Dim::kAngle:
      return "rad";
    case Dim::kAcceleration:
      return "m/s^2";
  }
  return "";
}

std::string accepted_units(Dim dim) {
  const auto& us = units_of(dim);
  if (us.empty()) return "a plain number";
  std::string s = "a number in SI or a string with one of the units";
  for (std::size_t i = 0; i < us.size(); ++i) s += std::string(i ? ", " : " ") + us[i].name;
  return s;
}

std::optional<double> parse_quantity(std::string_view text, Dim dim, std::string* why) {
  const std::string s(text);
  const char* begin = s.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (end == begin) {
    if (why) *why = "'" + s + "' does not start with a number";
    return std::nullopt;
  }
  if (!std::isfinite(value)) {
    if (why) *why = "'" + s + "' is not a finite number";
    return std::nullopt;
  }
  std::string unit(end);
  while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.front()))) unit.erase(0, 1);
  while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.back()))) unit.pop_back();
  if (unit.empty()) return value;
  for (const Unit& u : units_of(dim)) {
    if (unit == u.name) return value * u.to_si;
  }
  if (why) *why = "unit '" + unit + "' does not fit this quantity";
  return std::nullopt;
}

}  // namespace talus::io
