// The bad-input rows of the command line itself (bad_input_rows.hpp): unknown commands answered with the
// nearest one, option values out of range said plainly, `--set` overrides blamed on `--set`, and the TOML
// slips a user makes most (a value with a unit left unquoted), each with the one line it must give.
#include <string>
#include <vector>

#include "bad_input_rows.hpp"

namespace talus_test {
namespace {
const std::string kCase = "name = \"x\"\n";
const std::string kCommands = "(expected one of fea, calibrate, run, resume, bench, plot, sweep, report; see";
const std::string kLengthUnits =
    "(expected a number in SI or a string with one of the units m, cm, mm, um, km)";
}  // namespace

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
std::vector<Row> command_line_rows() {
  return {
      // ---- commands
      {.name = "cli_misspelt_command",
       .command = "runn",
       .input = Input::kNone,
       .expect = {"unknown command 'runn'; did you mean 'run'?", kCommands},
       .args = "case.toml"},
      {.name = "cli_misspelt_command_swapped",
       .command = "reprot",
       .input = Input::kNone,
       .expect = {"unknown command 'reprot'; did you mean 'report'?"},
       .args = "out/demo"},
      {.name = "cli_unknown_command",
       .command = "xyzzy",
       .input = Input::kNone,
       .expect = {"unknown command 'xyzzy' ", kCommands}},
      {.name = "cli_no_command",
       .command = "",
       .input = Input::kNone,
       .expect = {"no command given", kCommands}},
      // ---- option values
      {.name = "run_zero_threads",
       .command = "run",
       .content = kCase,
       .expect = {"value 0 is out of range (expected an integer >= 1)"},
       .args = "--threads 0",
       .file = "--threads"},
      {.name = "run_threads_not_a_number",
       .command = "run",
       .content = kCase,
       .expect = {"'two' is not an integer (expected an integer >= 1)"},
       .args = "--threads two",
       .file = "--threads"},
      {.name = "resume_negative_threads",
       .command = "resume",
       .input = Input::kDirectory,
       .expect = {"value -1 is out of range (expected an integer >= 1)"},
       .args = "--threads=-1",
       .file = "--threads"},
      {.name = "sweep_zero_jobs",
       .command = "sweep",
       .content = kCase,
       .expect = {"value 0 is out of range (expected an integer >= 1)"},
       .args = "--jobs 0",
       .file = "--jobs"},
      // ---- --set: the message names --set, not the case file the override was applied to
      {.name = "run_unknown_key_from_set",
       .command = "run",
       .content = kCase,
       .expect = {"sample.d_mni: unknown key; did you mean 'sample.d_min'?"},
       .args = "--set sample.d_mni=0.002",
       .file = "--set"},
      {.name = "run_unknown_table_from_set",
       .command = "run",
       .content = kCase,
       .expect = {"materail: unknown key; did you mean 'material'?"},
       .args = "--set materail.kn=2e7",
       .file = "--set"},
      {.name = "run_out_of_range_from_set",
       .command = "run",
       .content = kCase,
       .expect = {"sample.d_min: value -1 m is out of range", "(expected > 0 m)"},
       .args = "--set sample.d_min=-1",
       .file = "--set"},
      {.name = "run_wrong_unit_from_set_over_the_file",  // the file's valid value replaced by a bad one
       .command = "run",
       .content = "[sample]\nd_min = \"2 mm\"\n",
       .expect = {"sample.d_min: unit 'kg' does not fit this quantity", kLengthUnits},
       .args = "--set 'sample.d_min=2 kg'",
       .file = "--set"},
      {.name = "run_malformed_set",
       .command = "run",
       .content = kCase,
       .expect = {"nonsense: not of the form KEY=VALUE", "(expected --set KEY=VALUE)"},
       .args = "--set nonsense",
       .file = "--set"},
      {.name = "run_set_into_a_value",
       .command = "run",
       .content = kCase,
       .expect = {"name.x: 'name' is not a table", "(expected a dotted key)"},
       .args = "--set name.x=1",
       .file = "--set"},
      // ---- a value with a unit left unquoted: a TOML syntax error, with the hint to quote it
      {.name = "run_unquoted_unit",
       .command = "run",
       .content = "[test]\nkind = \"biaxial\"\nconfining_pressure = 4 MPa\n",
       .at = "confining_pressure",
       .expect = {"TOML syntax error",
                  "a value with a unit is a string in quotes: confining_pressure = \"4 MPa\"",
                  "(expected valid TOML)"}},
      {.name = "run_unquoted_unit_without_space",
       .command = "run",
       .content = "[sample]\nd_min = 2mm  # the smallest\n",
       .at = "d_min",
       .expect = {"a value with a unit is a string in quotes: d_min = \"2 mm\""}},
      {.name = "run_unquoted_unit_with_exponent",
       .command = "run",
       .content = "[material]\nkn = 2e7 N/m\n",
       .at = "kn",
       .expect = {"a value with a unit is a string in quotes: kn = \"2e7 N/m\""}},
      // ---- a grading curve's sizes are lengths (units accepted), its percentages plain numbers
      {.name = "run_gradation_size_with_wrong_unit",
       .command = "run",
       .content = "[sample]\ndistribution = \"gradation\"\ngradation = [[\"1 kg\", 0], [\"3 mm\", 100]]\n",
       .at = "gradation =",
       .expect = {"sample.gradation: unit 'kg' does not fit this quantity", kLengthUnits}},
      {.name = "run_gradation_percent_with_unit",
       .command = "run",
       .content =
           "[sample]\ndistribution = \"gradation\"\ngradation = [[\"1 mm\", \"0 mm\"], [\"3 mm\", 100]]\n",
       .at = "gradation =",
       .expect = {"sample.gradation: unit 'mm' does not fit this quantity", "(expected a plain number)"}},
  };
}
#pragma GCC diagnostic pop

}  // namespace talus_test
