#pragma once
// One FE body analysed from an FE spec: shared by `talus fea` and `talus calibrate`.
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "breakage/analyse.hpp"
#include "io/fea_spec.hpp"

namespace talus::app {

struct FeaOutcome {
  std::unique_ptr<fem::BodyModel> model;
  breakage::Scratch scratch;  // element stresses (ws) and safety (elements) of the analysis
  breakage::BreakageDecision decision;
};

// Meshes, loads, supports and analyses the spec's body. Throws InputError for supports that leave a
// rigid-body motion free.
FeaOutcome run_fea(const io::FeaSpec& spec);

// result.json content (INTERFACE.md).
nlohmann::ordered_json fea_result_json(const io::FeaSpec& spec, const FeaOutcome& out);
// Writes result.json, elements.csv and mesh.vtu into `dir` (each atomically).
void write_fea_outputs(const io::FeaSpec& spec, const FeaOutcome& out, const std::filesystem::path& dir);

}  // namespace talus::app
