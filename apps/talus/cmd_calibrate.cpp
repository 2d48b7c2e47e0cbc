// `talus calibrate LABTESTS.toml [--out DIR] [--force] [--no-plot]`: Rat and Ind at the failure load of
// each lab test, their means per test type and straight-line trends against nu, sigma_c and the
// deviatoric stress (docs/lab-tests.md). Figures by the Python package (talus.plot.calibration).
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "fea_run.hpp"
#include "io/files.hpp"
#include "io/lab_tests.hpp"
#include "python_launcher.hpp"

namespace {

namespace fs = std::filesystem;

struct CalibrateOptions {
  std::string file;
  std::string out;
  bool force = false;
  bool no_plot = false;
  bool quiet = false;
};

struct Row {
  const talus::io::LabTest* test;
  talus::breakage::BreakageDecision d;
};

// Least-squares line y = a + b x with its coefficient of determination.
nlohmann::ordered_json linear_fit(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i] / n, my += y[i] / n;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  nlohmann::ordered_json f;
  f["n"] = x.size();
  if (x.size() < 2 || sxx <= 0.0) {
    f["slope"] = nullptr;
    f["intercept"] = nullptr;
    f["r2"] = nullptr;
    return f;
  }
  const double b = sxy / sxx;
  f["slope"] = b;
  f["intercept"] = my - b * mx;
  f["r2"] = syy > 0.0 ? sxy * sxy / (sxx * syy) : 1.0;
  return f;
}

int calibrate(const CalibrateOptions& o) {
  using talus::io::format_double;
  const auto tests = talus::io::read_lab_tests(o.file);
  const fs::path out = o.out.empty() ? fs::path("out") / fs::path(o.file).stem() : fs::path(o.out);
  talus::io::prepare_output_dir(out, o.force);
  std::vector<Row> rows;
  for (const auto& t : tests) rows.push_back({&t, talus::app::run_fea(t.spec).decision});
  std::ostringstream csv;
  csv << "name,type,nu,sigma_c_pa,confining_pa,failure_load_n,deviatoric_pa,n_elements,n_plastic,n_crossed,"
         "rat,ind,"
         "breaks\n";
  for (const Row& r : rows) {
    const auto& s = r.test->spec;
    csv << r.test->name << ',' << to_string(r.test->type) << ',' << format_double(s.model.elastic.poisson)
        << ',' << format_double(s.breakage.rock.sigma_c) << ',' << format_double(r.test->confining_stress)
        << ',' << format_double(r.test->failure_load) << ',' << format_double(r.test->deviatoric) << ','
        << r.d.n_elements << ',' << r.d.n_plastic << ',' << r.d.n_crossed << ',' << format_double(r.d.rat)
        << ',' << format_double(r.d.ind) << ',' << (r.d.breaks ? 1 : 0) << '\n';
  }
  talus::io::write_file_atomic(out / "calibration.csv", csv.str());
  nlohmann::ordered_json summary;
  summary["file"] = o.file;
  summary["n_tests"] = rows.size();
  std::map<std::string, std::vector<const Row*>> by_type;
  for (const Row& r : rows) by_type[to_string(r.test->type)].push_back(&r);
  for (const auto& [type, list] : by_type) {
    double rat = 0, ind = 0;
    const double n = static_cast<double>(list.size());
    for (const Row* r : list) rat += r->d.rat / n, ind += r->d.ind / n;
    summary["mean_by_type"][type] = {{"n", list.size()}, {"rat", rat}, {"ind", ind}};
  }
  std::vector<double> nu, sc, q, rat, ind;
  for (const Row& r : rows) {
    nu.push_back(r.test->spec.model.elastic.poisson);
    sc.push_back(r.test->spec.breakage.rock.sigma_c);
    q.push_back(r.test->deviatoric);
    rat.push_back(r.d.rat);
    ind.push_back(r.d.ind);
  }
  for (const auto& [name, x] : {std::pair{"nu", &nu}, {"sigma_c_pa", &sc}, {"deviatoric_pa", &q}}) {
    summary["fits"]["rat_vs_" + std::string(name)] = linear_fit(*x, rat);
    summary["fits"]["ind_vs_" + std::string(name)] = linear_fit(*x, ind);
  }
  talus::io::write_file_atomic(out / "summary.json", summary.dump(2) + "\n");
  if (!o.quiet) {
    for (const auto& [type, m] : summary["mean_by_type"].items())
      fmt::print(stderr, "talus calibrate: {} ({} tests): mean Rat {:.3f}, mean Ind {:.3f}\n", type,
                 m["n"].get<int>(), m["rat"].get<double>(), m["ind"].get<double>());
  }
  if (o.no_plot) return 0;
  if (talus::app::run_python_module("talus.plot", {out.string()}) != 0) {
    fmt::print(stderr,
               "talus: error: the figures failed (python3 -m talus.plot); the CSV and summary are in {}\n",
               out.string());
    return 1;
  }
  return 0;
}

}  // namespace

void register_calibrate_command(CLI::App& app) {
  auto opts = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand("calibrate", "Rat and Ind at failure for a set of lab tests");
  cmd->add_option("labtests", opts->file, "Lab-test file (TOML)")->required();
  cmd->add_option("--out", opts->out, "Output folder (default out/<file stem>)");
  cmd->add_flag("--force", opts->force, "Overwrite an output folder that already holds results");
  cmd->add_flag("--no-plot", opts->no_plot, "Write the CSV and summary only, no figures");
  cmd->add_flag("--quiet", opts->quiet, "No summary lines on stderr");
  cmd->callback([opts]() {
    const int rc = calibrate(*opts);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}
