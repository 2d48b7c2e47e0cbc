#pragma once
// Lab tests for `talus calibrate` (docs/lab-tests.md): each is turned into an FE spec loaded at its
// failure load, and the Rat and Ind there are the calibration data.
#include <string>
#include <vector>

#include "io/fea_spec.hpp"

namespace talus::io {

enum class LabTestType { kUnconfined, kTriaxial, kBrazilian };
const char* to_string(LabTestType t);

struct LabTest {
  std::string name;
  LabTestType type = LabTestType::kUnconfined;
  double width = 0.0, height = 0.0;  // m (unconfined, triaxial)
  double diameter = 0.0;             // m (brazilian)
  double failure_load = 0.0;         // N: axial force (unconfined, triaxial) or diametral load (brazilian)
  double confining_stress = 0.0;     // Pa, compression positive (triaxial)
  double loading_width = 0.0;        // m: arc over which a Brazilian load is spread
  FeaSpec spec;                      // the FE spec the test becomes
  // Deviatoric stress at failure (Pa): P/(W t) - sigma3 for a specimen; 8P/(pi D t) (= sigma1 - sigma3 at
  // the centre) for a Brazilian disc.
  double deviatoric = 0.0;
};

// Reads a lab-test file: optional top-level [rock], [fem], [breakage] defaults and one [[test]] table per
// test (each may override [test.rock]). Throws talus::InputError on any problem.
std::vector<LabTest> read_lab_tests(const std::string& path);

}  // namespace talus::io
