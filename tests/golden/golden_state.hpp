#pragma once
// The stored side of the golden regression cases (test_golden.cpp): the state kept of a run, its CSV form,
// the comparison with stated tolerances, the drift measurement, and the data files with their provenance.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace talus_golden {

// Tolerances (test_golden.cpp's top comment says why these, and how far round-off moves the cases).
inline constexpr double kPositionTol = 1e-9;  // x mean particle size
inline constexpr double kAngleTol = 1e-9;     // rad
inline constexpr double kVelocityTol = 1e-7;  // x largest speed (omega: x largest speed / half the mean size)
inline constexpr double kTotalTol = 1e-7;     // relative

// What is stored: the particles after the last step, and a few totals.
struct ParticleRow {
  std::int64_t id = 0;
  std::array<double, 6> v{};  // x, y, angle, vx, vy, omega
};
inline constexpr const char* kParticleHeader = "id,x_m,y_m,angle_rad,vx_m_s,vy_m_s,omega_rad_s";
inline constexpr const char* kFieldNames[6] = {"x", "y", "angle", "vx", "vy", "omega"};

struct Total {
  std::string name;
  double value = 0;
  bool exact = false;  // a count
};

struct GoldenState {
  std::vector<ParticleRow> particles;
  std::vector<Total> totals;
  double mean_size = 0;  // m (min Feret width), the position scale; stored as the total mean_size_m
};

// The scales of the tolerances, from a state: the mean particle size and the largest particle speed.
struct Scales {
  double size = 0;   // m
  double speed = 0;  // m/s
};

// The largest differences between two states in units of the tolerances' scales (x, y: of the mean size;
// angle: rad; vx, vy, omega r: of the largest speed; totals: relative), and whether every count agrees.
struct Drift {
  double position = 0;
  double angle = 0;
  double velocity = 0;
  double omega = 0;
  double totals = 0;
  bool counts_equal = true;
};

double total(const GoldenState& g, const std::string& name);  // NaN when absent
std::string format17(double x);                               // %.17g: round-trips a double
std::string to_csv(const std::string& name, const GoldenState& g);
bool parse_csv(const std::string& text, GoldenState& g, std::string& error);
Scales scales_of(const GoldenState& g);
std::array<double, 6> tolerances(const Scales& sc);
// One line per value outside its tolerance (empty: the states agree).
std::vector<std::string> compare(const GoldenState& stored, const GoldenState& now);
Drift drift_between(const GoldenState& ref, const GoldenState& other);

std::filesystem::path data_path(const std::string& name, const char* ext);
std::string regenerate_command(const std::string& name);
bool update_requested();  // TALUS_UPDATE_GOLDEN set and not 0
std::string provenance(const std::string& name, double seconds);
bool read_file(const std::filesystem::path& path, std::string& text);
void write_file(const std::filesystem::path& path, const std::string& text);

}  // namespace talus_golden
