#include "run_files.hpp"

#include "core/error.hpp"
#include "io/case_config.hpp"
#include "io/fea_spec.hpp"
#include "io/files.hpp"

namespace talus::app {

std::filesystem::path output_folder(const std::string& out, const std::string& file) {
  namespace fs = std::filesystem;
  return out.empty() ? fs::path("out") / fs::path(file).stem() : fs::path(out);
}

CaseEnd run_case_request(const CaseRequest& r, const RunHooks& hooks) {
  std::vector<std::string> overrides = r.overrides;
  if (r.threads > 0) overrides.push_back("run.threads=" + std::to_string(r.threads));
  // 1. Read and validate everything before touching the output folder.
  const io::LoadedCase loaded = r.case_file.empty() ? io::load_case_text(r.case_text, r.case_name, overrides)
                                                    : io::load_case(r.case_file, overrides);
  if (r.case_file.empty() && r.out.empty()) throw RunError("a config given as text needs an output folder");
  const std::filesystem::path out = output_folder(r.out, r.case_file);
  io::prepare_output_dir(out, r.force);
  io::write_file_atomic(out / "config.resolved.toml", loaded.resolved_toml);
  return run_case_into(loaded.value, out, hooks);
}

FeaOutcome run_fea_into(const std::string& spec_file, const std::filesystem::path& out, bool force) {
  const io::FeaSpec spec = io::read_fea_spec(spec_file);
  io::prepare_output_dir(out, force);
  FeaOutcome r = run_fea(spec);
  write_fea_outputs(spec, r, out);
  return r;
}

}  // namespace talus::app
