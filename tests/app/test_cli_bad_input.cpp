// Bad input end to end (issue 7): every command refuses each kind of bad input with exit status 2 and the
// one line of INTERFACE.md on stderr, `talus: error: FILE:LINE: KEY: what is wrong (expected ...)`, and
// writes nothing to its output folder. One table row per bad input (docs/robustness.md lists them).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cli_helpers.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using talus_test::count_lines;
using talus_test::slurp;

namespace {

enum class Input {
  kText,       // a file holding `content`
  kMissing,    // a path that does not exist
  kDirectory,  // an empty folder where a file is expected
  kFolder,     // resume: a folder holding `files`
  kPath,       // the path in `content` as it is (a device)
};

struct Row {
  std::string name;     // gtest name: letters, digits, underscores
  std::string command;  // run | fea | calibrate | resume
  Input input = Input::kText;
  std::string content;                                     // the file (kText)
  std::vector<std::pair<std::string, std::string>> files;  // name and content of each file (kFolder)
  // Text whose (first) line the message must name as FILE:LINE; empty when no line applies.
  std::string at;
  std::vector<std::string> expect;  // substrings of the message: the key and what was expected
  int exit_code = 2;
  std::string args;  // extra arguments (--set overrides)
  // The FILE the message must start with when it is not the input path; a path relative to the input
  // folder (kFolder), or "--set".
  std::string file;
  // Set while the current code gets this row wrong and the fix lies outside the loaders: the row still
  // runs, and its problems are printed as a KNOWN BUG instead of failing; it fails once the row passes,
  // so the mark is removed with the fix.
  std::string known_bug;
};

// The fea rows share a body-plus-two-loads spec in which only the body polygon changes.
std::string spec_with_polygon(const std::string& polygon, const std::string& more = {},
                              const std::string& support = "equilibrium") {
  return "[body]\n"
         "polygon = " +
         polygon +
         "\n"
         "thickness = \"1 cm\"\n"
         "[fem]\n"
         "elements = 100\n"
         "support = \"" +
         support +
         "\"\n"
         "[[load]]\n"
         "at = [0.0, 0.01]\n"
         "force = [0.0, -1000.0]\n"
         "[[load]]\n"
         "at = [0.0, -0.01]\n"
         "force = [0.0, 1000.0]\n" +
         more;
}
const std::string kSquare = "[[-0.01, -0.01], [0.01, -0.01], [0.01, 0.01], [-0.01, 0.01]]";

// A lab-test file with one unconfined test whose last keys are `more`.
std::string lab_test(const std::string& more) {
  return "[rock]\n"
         "sigma_c = \"300 MPa\"\n"
         "E = \"70 GPa\"\n"
         "nu = 0.17\n"
         "[[test]]\n"
         "name = \"t\"\n"
         "type = \"unconfined\"\n"
         "width = \"2.5 cm\"\n"
         "height = \"5 cm\"\n" +
         more;
}

// Bytes that are not text: the start of an ELF header (NUL bytes), and invalid UTF-8.
const std::string kElf(
    "\x7f"
    "ELF\x02\x01\x01\0\0\0\0\0\0\0\0\0\x03\0\x3e\0",
    20);
const std::string kBadUtf8 = "name = \"\xff\xfe\xfd\"\n";

const std::string kOneMpa = "[test]\nkind = \"biaxial\"\n";

// Each row names only the fields it sets (designated initializers); GCC 12 still warns about the others,
// which take their defaults by design.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
std::vector<Row> rows() {
  const std::string not_convex = "body.polygon: not convex or self-intersecting";
  const std::string polygon_expected = "(expected at least 3 distinct vertices of a convex polygon)";
  const std::string pressure_units =
      "(expected a number in SI or a string with one of the units Pa, kPa, MPa, GPa)";
  return {
      // ---- talus run: unknown keys, with the nearest valid key suggested
      {.name = "run_unknown_key",
       .command = "run",
       .content = "[sample]\nd_mni = 0.002\n",
       .at = "d_mni",
       .expect = {"sample.d_mni: unknown key; did you mean 'sample.d_min'?"}},
      {.name = "run_unknown_table",
       .command = "run",
       .content = "[materail]\nkn = 2e7\n",
       .at = "[materail]",
       .expect = {"materail: unknown key; did you mean 'material'?"}},
      {.name = "run_unknown_key_in_test",
       .command = "run",
       .content = kOneMpa + "confining_presure = \"1 MPa\"\n",
       .at = "confining_presure",
       .expect = {"test.confining_presure: unknown key; did you mean 'test.confining_pressure'?"}},
      {.name = "run_unknown_key_from_set",
       .command = "run",
       .content = "name = \"x\"\n",
       .expect = {"sample.d_mni: unknown key; did you mean 'sample.d_min'?"},
       .args = "--set sample.d_mni=0.002"},
      // ---- wrong types
      {.name = "run_string_for_integer",
       .command = "run",
       .content = "[sample]\nn_particles = \"many\"\n",
       .at = "n_particles",
       .expect = {"sample.n_particles: found a string", "(expected an integer)"}},
      {.name = "run_fraction_for_integer",
       .command = "run",
       .content = "[sample]\nn_particles = 10.5\n",
       .at = "n_particles",
       .expect = {"sample.n_particles: found a number", "(expected an integer)"}},
      {.name = "run_string_for_boolean",
       .command = "run",
       .content = "[breakage]\nenabled = \"yes\"\n",
       .at = "enabled",
       .expect = {"breakage.enabled: found a string", "(expected true or false)"}},
      {.name = "run_array_for_number",
       .command = "run",
       .content = "[material]\nkn = [2e7]\n",
       .at = "kn",
       .expect = {"material.kn: found an array",
                  "(expected a number in SI or a string with one of the units N/m"}},
      {.name = "run_number_for_table",
       .command = "run",
       .content = "sample = 5\n",
       .at = "sample",
       .expect = {"sample: found an integer", "(expected a table [sample])"}},
      {.name = "run_number_for_choice",
       .command = "run",
       .content = "[test]\nkind = 3\n",
       .at = "kind",
       .expect = {"test.kind: found an integer", "(expected one of deposition, compression, biaxial)"}},
      {.name = "run_scalar_for_point",
       .command = "run",
       .content = "[dem]\ngravity = -9.81\n",
       .at = "gravity",
       .expect = {"dem.gravity: found a number", "(expected an array of numbers)"}},
      // ---- out-of-range values
      {.name = "run_negative_d_min",
       .command = "run",
       .content = "[sample]\nd_min = -0.002\n",
       .at = "d_min",
       .expect = {"sample.d_min: value -0.002 m is out of range", "(expected > 0 m)"}},
      {.name = "run_negative_d_min_with_unit",
       .command = "run",
       .content = "[sample]\nd_min = \"-2 mm\"\n",
       .at = "d_min",
       .expect = {"sample.d_min: value -0.002 m is out of range", "(expected > 0 m)"}},
      {.name = "run_negative_kn",
       .command = "run",
       .content = "[material]\nkn = -2e7\n",
       .at = "kn",
       .expect = {"material.kn: value -2e+07 N/m is out of range", "(expected > 0 N/m)"}},
      {.name = "run_zero_kn",
       .command = "run",
       .content = "[material]\nkn = \"0 kN/m\"\n",
       .at = "kn",
       .expect = {"material.kn: value 0 N/m is out of range", "(expected > 0 N/m)"}},
      {.name = "run_negative_friction",
       .command = "run",
       .content = "[material]\nfriction = -0.1\n",
       .at = "friction",
       .expect = {"material.friction: value -0.1 is out of range", "(expected >= 0)"}},
      {.name = "run_rat_f_zero",
       .command = "run",
       .content = "[breakage]\nrat_f = 0\n",
       .at = "rat_f",
       .expect = {"breakage.rat_f: value 0 is out of range", "(expected > 0 and <= 1)"}},
      {.name = "run_rat_f_above_one",
       .command = "run",
       .content = "[breakage]\nrat_f = 1.5\n",
       .at = "rat_f",
       .expect = {"breakage.rat_f: value 1.5 is out of range", "(expected > 0 and <= 1)"}},
      {.name = "run_nu_negative",
       .command = "run",
       .content = "[rock]\nnu = -0.1\n",
       .at = "nu",
       .expect = {"rock.nu: value -0.1 is out of range", "(expected >= 0 and < 0.5)"}},
      {.name = "run_nu_one_half",
       .command = "run",
       .content = "[rock]\nnu = 0.5\n",
       .at = "nu",
       .expect = {"rock.nu: value 0.5 is out of range", "(expected >= 0 and < 0.5)"}},
      {.name = "run_d_min_above_d_max",
       .command = "run",
       .content = "[sample]\nd_min = \"5 mm\"\nd_max = \"4 mm\"\n",
       .at = "d_min",
       .expect = {"sample.d_min: d_min is larger than d_max", "(expected d_min <= d_max)"}},
      {.name = "run_two_vertices",
       .command = "run",
       .content = "[sample]\nvertices_min = 2\n",
       .at = "vertices_min",
       .expect = {"sample.vertices_min: value 2 is out of range", "(expected an integer >= 3"}},
      {.name = "run_zero_elements",
       .command = "run",
       .content = "[fem]\nelements_per_particle = 0\n",
       .at = "elements_per_particle",
       .expect = {"fem.elements_per_particle: value 0 is out of range", "(expected an integer >= 8"}},
      {.name = "run_negative_elements",
       .command = "run",
       .content = "[fem]\nelements_per_particle = -5\n",
       .at = "elements_per_particle",
       .expect = {"fem.elements_per_particle: value -5 is out of range", "(expected an integer >= 8"}},
      {.name = "run_negative_seed",
       .command = "run",
       .content = "[sample]\nseed = -1\n",
       .at = "seed",
       .expect = {"sample.seed: value -1 is out of range", "(expected an integer >= 0)"}},
      {.name = "run_out_of_range_from_set",
       .command = "run",
       .content = "name = \"x\"\n",
       .expect = {"sample.d_min: value -1 m is out of range", "(expected > 0 m)"},
       .args = "--set sample.d_min=-1"},
      // ---- units that do not fit the quantity
      {.name = "run_mass_for_pressure",
       .command = "run",
       .content = kOneMpa + "confining_pressure = \"2 kg\"\n",
       .at = "confining_pressure",
       .expect = {"test.confining_pressure: unit 'kg' does not fit this quantity", pressure_units}},
      {.name = "run_length_for_stiffness",
       .command = "run",
       .content = "[material]\nkn = \"5 mm\"\n",
       .at = "kn",
       .expect = {"material.kn: unit 'mm' does not fit this quantity", "N/m, kN/m, MN/m, N/mm)"}},
      {.name = "run_unit_on_plain_number",
       .command = "run",
       .content = "[material]\nfriction = \"0.5 m\"\n",
       .at = "friction",
       .expect = {"material.friction: unit 'm' does not fit this quantity", "(expected a plain number)"}},
      {.name = "run_no_number",
       .command = "run",
       .content = "[sample]\nd_max = \"big\"\n",
       .at = "d_max",
       .expect = {"sample.d_max: 'big' does not start with a number", "m, cm, mm, um, km)"}},
      // ---- NaN and infinite numbers
      {.name = "run_nan",
       .command = "run",
       .content = "[sample]\nd_min = nan\n",
       .at = "d_min",
       .expect = {"sample.d_min: value is NaN or infinite", "(expected a finite number)"}},
      {.name = "run_inf",
       .command = "run",
       .content = "[material]\nkn = inf\n",
       .at = "kn",
       .expect = {"material.kn: value is NaN or infinite", "(expected a finite number)"}},
      {.name = "run_minus_inf",
       .command = "run",
       .content = "[material]\nfriction = -inf\n",
       .at = "friction",
       .expect = {"material.friction: value is NaN or infinite", "(expected a finite number)"}},
      {.name = "run_nan_with_unit",
       .command = "run",
       .content = kOneMpa + "confining_pressure = \"nan MPa\"\n",
       .at = "confining_pressure",
       .expect = {"test.confining_pressure: 'nan MPa' is not a finite number", pressure_units}},
      {.name = "run_inf_in_point",
       .command = "run",
       .content = "[dem]\ngravity = [0.0, inf]\n",
       .at = "gravity",
       .expect = {"dem.gravity: an element is NaN or infinite", "(expected finite numbers)"}},
      {.name = "run_nan_for_integer",
       .command = "run",
       .content = "[sample]\nn_particles = nan\n",
       .at = "n_particles",
       .expect = {"sample.n_particles: found a number", "(expected an integer)"}},
      // ---- unknown choice values
      {.name = "run_unknown_boundary",
       .command = "run",
       .content = kOneMpa + "boundary = \"rubber\"\n",
       .at = "boundary",
       .expect = {"test.boundary: unknown value 'rubber'", "(expected one of particles, walls)"}},
      {.name = "run_unknown_criterion",
       .command = "run",
       .content = "[breakage]\ncriterion = \"maybe\"\n",
       .at = "criterion",
       .expect = {"breakage.criterion: unknown value 'maybe'", "(expected one of rat, ind, both)"}},
      {.name = "run_misspelt_choice",
       .command = "run",
       .content = "[fem]\nplane = \"strian\"\n",
       .at = "plane",
       .expect = {"fem.plane: unknown value 'strian'; did you mean 'strain'?",
                  "(expected one of strain, stress)"}},
      {.name = "run_unknown_test_kind",
       .command = "run",
       .content = "[test]\nkind = \"triaxial\"\n",
       .at = "kind",
       .expect = {"test.kind: unknown value 'triaxial'",
                  "(expected one of deposition, compression, biaxial)"}},
      // ---- files that are not a case at all
      {.name = "run_empty_file",
       .command = "run",
       .content = "",
       .expect = {"file is empty", "(expected a TOML file)"}},
      {.name = "run_blank_file",
       .command = "run",
       .content = " \n\t\n\n",
       .expect = {"file is empty", "(expected a TOML file)"}},
      {.name = "run_truncated_in_string",
       .command = "run",
       .content = "[sample]\nn_particles = 100\nd_min = \"2 m",
       .at = "d_min",
       .expect = {"TOML syntax error", "(expected valid TOML)"}},
      {.name = "run_truncated_in_header",
       .command = "run",
       .content = "[sample]\nn_particles = 100\n[mater",
       .at = "[mater",
       .expect = {"TOML syntax error", "(expected valid TOML)"}},
      {.name = "run_binary_file",
       .command = "run",
       .content = kElf,
       .expect = {"is a binary file, not TOML text", "(expected a TOML file)"}},
      {.name = "run_invalid_utf8",
       .command = "run",
       .content = kBadUtf8,
       .expect = {"is a binary file, not TOML text", "(expected a TOML file)"}},
      {.name = "run_control_characters",
       .command = "run",
       .content = "\x01\x02\x03 = 4\n",
       .at = "\x01",
       .expect = {"TOML syntax error", "(expected valid TOML)"}},
      {.name = "run_missing_file",
       .command = "run",
       .input = Input::kMissing,
       .expect = {"file not found", "(expected a readable TOML file)"}},
      {.name = "run_directory",
       .command = "run",
       .input = Input::kDirectory,
       .expect = {"is a directory", "(expected a TOML file)"}},
      {.name = "run_dev_null",
       .command = "run",
       .input = Input::kPath,
       .content = "/dev/null",
       .expect = {"file is empty", "(expected a TOML file)"}},
      {.name = "run_endless_device",  // read in bounded chunks, not to the end that never comes
       .command = "run",
       .input = Input::kPath,
       .content = "/dev/zero",
       .expect = {"is larger than 64 MiB, not an input file", "(expected a TOML file)"}},
      {.name = "run_malformed_set",
       .command = "run",
       .content = "name = \"x\"\n",
       .expect = {"nonsense: not of the form KEY=VALUE", "(expected --set KEY=VALUE)"},
       .args = "--set nonsense",
       .file = "--set"},
      {.name = "run_set_into_a_value",
       .command = "run",
       .content = "name = \"x\"\n",
       .expect = {"name.x: 'name' is not a table", "(expected a dotted key)"},
       .args = "--set name.x=1",
       .file = "--set"},

      // ---- talus fea: FE-spec polygons
      {.name = "fea_non_convex_polygon",
       .command = "fea",
       .content =
           spec_with_polygon("[[-0.01, -0.01], [0.01, -0.01], [0.0, 0.0], [0.01, 0.01], [-0.01, 0.01]]"),
       .at = "polygon",
       .expect = {not_convex, polygon_expected}},
      {.name = "fea_self_intersecting_polygon",  // a bow tie with lobes of different size
       .command = "fea",
       .content = spec_with_polygon("[[0.0, 0.0], [0.02, 0.02], [0.02, 0.0], [0.0, 0.01]]"),
       .at = "polygon",
       .expect = {not_convex, polygon_expected}},
      {.name = "fea_star_polygon",  // every turn to the left, but the outline winds twice
       .command = "fea",
       .content = spec_with_polygon("[[0.0, 0.01], [0.00588, -0.00809], [-0.00951, 0.00309], [0.00951, "
                                    "0.00309], [-0.00588, -0.00809]]"),
       .at = "polygon",
       .expect = {not_convex, polygon_expected}},
      {.name = "fea_repeated_vertex",
       .command = "fea",
       .content =
           spec_with_polygon("[[-0.01, -0.01], [0.01, -0.01], [0.01, -0.01], [0.01, 0.01], [-0.01, 0.01]]"),
       .at = "polygon",
       .expect = {"body.polygon: repeated vertex", polygon_expected}},
      {.name = "fea_closed_polygon",  // the first vertex repeated at the end
       .command = "fea",
       .content =
           spec_with_polygon("[[-0.01, -0.01], [0.01, -0.01], [0.01, 0.01], [-0.01, 0.01], [-0.01, -0.01]]"),
       .at = "polygon",
       .expect = {"body.polygon: repeated vertex", polygon_expected}},
      {.name = "fea_zero_area_polygon",
       .command = "fea",
       .content = spec_with_polygon("[[-0.01, -0.01], [0.0, 0.0], [0.01, 0.01]]"),
       .at = "polygon",
       .expect = {"body.polygon: zero area", polygon_expected}},
      {.name = "fea_two_vertices",
       .command = "fea",
       .content = spec_with_polygon("[[-0.01, -0.01], [0.01, -0.01]]"),
       .at = "polygon",
       .expect = {"body.polygon: fewer than 3 vertices", polygon_expected}},
      {.name = "fea_nan_vertex",
       .command = "fea",
       .content = spec_with_polygon("[[-0.01, -0.01], [nan, -0.01], [0.01, 0.01], [-0.01, 0.01]]"),
       .at = "polygon",
       .expect = {"body.polygon: a coordinate is NaN or infinite", "(expected finite numbers)"}},
      {.name = "fea_vertex_not_a_pair",
       .command = "fea",
       .content = spec_with_polygon("[[-0.01, -0.01], [0.01], [0.01, 0.01], [-0.01, 0.01]]"),
       .at = "polygon",
       .expect = {"body.polygon: an element is not a pair [x, y]",
                  "(expected an array of points [[x, y], ...])"}},
      {.name = "fea_non_convex_weak_zone",
       .command = "fea",
       .content = spec_with_polygon(kSquare,
                                    "[[weak_zone]]\n"
                                    "polygon = [[0.0, 0.0], [0.005, 0.0], [0.001, 0.001], [0.0, 0.005]]\n"
                                    "strength_factor = 0.2\n"),
       .at = "[0.0, 0.0], [0.005",
       .expect = {"weak_zone[0].polygon: not convex or self-intersecting", "(expected a convex polygon)"}},
      {.name = "fea_clockwise_polygon_is_accepted",
       .command = "fea",
       .content = spec_with_polygon("[[-0.01, -0.01], [-0.01, 0.01], [0.01, 0.01], [0.01, -0.01]]"),
       .exit_code = 0},
      // ---- other FE-spec errors
      {.name = "fea_missing_diameter",
       .command = "fea",
       .content = "[body]\nshape = \"disc\"\n[[load]]\nat = [0.0, 0.01]\nforce = [0.0, -1.0]\n",
       .at = "[body]",
       .expect = {"body.diameter: missing required value",
                  "(expected a number in SI or a string with one of the units m"}},
      {.name = "fea_missing_shape",
       .command = "fea",
       .content = "[body]\nthickness = \"1 cm\"\n",
       .at = "[body]",
       .expect = {"body.shape: missing required value", "(expected one of disc, rectangle)"}},
      {.name = "fea_missing_load_point",
       .command = "fea",
       .content = spec_with_polygon(kSquare, "[[load]]  # the third\nforce = [1.0, 1.0]\n"),
       .at = "# the third",
       .expect = {"load[2].at: missing required value", "(expected a point [x, y])"}},
      {.name = "fea_no_load",
       .command = "fea",
       .content = "[body]\nshape = \"rectangle\"\nwidth = 0.02\nheight = 0.02\n",
       .at = "[body]",
       .expect = {"load: no [[load]] given", "(expected at least one [[load]] table)"}},
      {.name = "fea_load_off_the_outline",
       .command = "fea",
       .content = spec_with_polygon(kSquare, "[[load]]\nat = [0.5, 0.5]\nforce = [1.0, 1.0]\n"),
       .at = "at = [0.5, 0.5]",
       .expect = {"load[2].at: point is not on the body's outline"}},
      {.name = "fea_unknown_key",
       .command = "fea",
       .content = "[body]\nshape = \"rectangle\"\nwidth = 0.02\nheight = 0.02\n[fem]\nelemnts = 100\n",
       .at = "elemnts",
       .expect = {"fem.elemnts: unknown key; did you mean 'fem.elements'?"}},
      {.name = "fea_zero_elements",
       .command = "fea",
       .content = "[body]\nshape = \"rectangle\"\nwidth = 0.02\nheight = 0.02\n[fem]\nelements = 0\n",
       .at = "elements",
       .expect = {"fem.elements: value 0 is out of range", "(expected an integer >= 2"}},
      {.name = "fea_elements_too_small",  // 1 um elements on a 2 cm body: 4e8 elements
       .command = "fea",
       .content =
           "[body]\nshape = \"rectangle\"\nwidth = 0.02\nheight = 0.02\n[fem]\nelement_size = \"1 um\"\n",
       .at = "element_size",
       .expect = {"fem.element_size: ", "elements"}},
      {.name = "fea_degenerate_size",  // its area overflows: once refused only by the mesher
       .command = "fea",
       .content = "[body]\nshape = \"rectangle\"\nwidth = 1e200\nheight = 1e200\n"
                  "[[load]]\nat = [0.0, 5e199]\nforce = [0.0, 1.0]\n",
       .at = "width",
       .expect = {"body.width: the outline of this size and centre is degenerate"}},
      {.name = "fea_unknown_support",
       .command = "fea",
       .content = spec_with_polygon(kSquare, "", "fixed"),
       .at = "support",
       .expect = {"fem.support: unknown value 'fixed'", "(expected one of given, equilibrium, paper)"}},
      {.name = "fea_nu_one_half",
       .command = "fea",
       .content = spec_with_polygon(kSquare, "[rock]\nnu = 0.5\n"),
       .at = "nu = 0.5",
       .expect = {"rock.nu: value 0.5 is out of range", "(expected >= 0 and < 0.5)"}},
      {.name = "fea_rat_f_above_one",
       .command = "fea",
       .content = spec_with_polygon(kSquare, "[breakage]\nrat_f = 1.5\n"),
       .at = "rat_f",
       .expect = {"breakage.rat_f: value 1.5 is out of range", "(expected > 0 and <= 1)"}},
      {.name = "fea_empty_file",
       .command = "fea",
       .content = "",
       .expect = {"file is empty", "(expected a TOML file)"}},
      {.name = "fea_truncated",
       .command = "fea",
       .content = "[body]\npolygon = [[0.0, 0.0], [0.01,",
       .at = "polygon",
       .expect = {"TOML syntax error", "(expected valid TOML)"}},
      {.name = "fea_binary_file",
       .command = "fea",
       .content = kElf,
       .expect = {"is a binary file, not TOML text"}},
      {.name = "fea_missing_file",
       .command = "fea",
       .input = Input::kMissing,
       .expect = {"file not found", "(expected a readable TOML file)"}},
      {.name = "fea_directory",
       .command = "fea",
       .input = Input::kDirectory,
       .expect = {"is a directory", "(expected a TOML file)"}},

      // ---- talus calibrate
      {.name = "calibrate_missing_failure_load",
       .command = "calibrate",
       .content = lab_test(""),
       .at = "[[test]]",
       .expect = {"test[0].failure_load: missing required value",
                  "(expected a number in SI or a string with one of the units N, kN, MN)"}},
      {.name = "calibrate_mass_for_force",
       .command = "calibrate",
       .content = lab_test("failure_load = \"2 kg\"\n"),
       .at = "failure_load",
       .expect = {"test[0].failure_load: unit 'kg' does not fit this quantity", "N, kN, MN)"}},
      {.name = "calibrate_unknown_test_type",
       .command = "calibrate",
       .content = "[[test]]\nname = \"a\"\ntype = \"shear\"\n",
       .at = "type",
       .expect = {"test[0].type: unknown value 'shear'",
                  "(expected one of unconfined, triaxial, brazilian)"}},
      {.name = "calibrate_nu_out_of_range",
       .command = "calibrate",
       .content = lab_test("failure_load = \"70 kN\"\n[test.rock]\nnu = 0.7\n"),
       .at = "nu = 0.7",
       .expect = {"test[0].rock.nu: value 0.7 is out of range", "(expected >= 0 and < 0.5)"}},
      {.name = "calibrate_unknown_key",
       .command = "calibrate",
       .content = lab_test("failure_load = \"70 kN\"\nheigth = \"5 cm\"\n"),
       .at = "heigth",
       .expect = {"test[0].heigth: unknown key; did you mean 'test[0].height'?"}},
      {.name = "calibrate_no_tests",
       .command = "calibrate",
       .content = "[rock]\nnu = 0.2\n",
       .at = "[rock]",
       .expect = {"test: no [[test]] given", "(expected one [[test]] table per lab test)"}},
      {.name = "calibrate_tests_not_tables",
       .command = "calibrate",
       .content = "test = [1, 2]\n",
       .at = "test",
       .expect = {"test: found an array", "(expected an array of tables [[test]])"}},
      {.name = "calibrate_truncated",
       .command = "calibrate",
       .content = "[[test]]\nname = \"a",
       .at = "name",
       .expect = {"TOML syntax error", "(expected valid TOML)"}},
      {.name = "calibrate_invalid_utf8",
       .command = "calibrate",
       .content = kBadUtf8,
       .expect = {"is a binary file, not TOML text"}},
      {.name = "calibrate_missing_file",
       .command = "calibrate",
       .input = Input::kMissing,
       .expect = {"file not found"}},

      // ---- talus resume on folders that are not results of talus run
      {.name = "resume_empty_folder",
       .command = "resume",
       .input = Input::kDirectory,
       .expect = {"not a result folder of talus run", "(expected a folder with config.resolved.toml)"}},
      {.name = "resume_missing_folder",
       .command = "resume",
       .input = Input::kMissing,
       .expect = {"not a result folder of talus run", "(expected a folder with config.resolved.toml)"}},
      {.name = "resume_a_file",
       .command = "resume",
       .content = "[sample]\nn_particles = 10\n",
       .expect = {"not a result folder of talus run", "(expected a folder with config.resolved.toml)"}},
      {.name = "resume_truncated_config",
       .command = "resume",
       .input = Input::kFolder,
       .files = {{"config.resolved.toml", "name = \"x\"\n[sample\n"}},
       .at = "[sample",
       .expect = {"TOML syntax error", "(expected valid TOML)"},
       .file = "config.resolved.toml"},
      {.name = "resume_binary_config",
       .command = "resume",
       .input = Input::kFolder,
       .files = {{"config.resolved.toml", kElf}},
       .expect = {"is a binary file, not TOML text"},
       .file = "config.resolved.toml"},
      {.name = "resume_config_out_of_range",
       .command = "resume",
       .input = Input::kFolder,
       .files = {{"config.resolved.toml", "[material]\nkn = -1.0\n"}},
       .at = "kn",
       .expect = {"material.kn: value -1 N/m is out of range", "(expected > 0 N/m)"},
       .file = "config.resolved.toml"},
      {.name = "resume_summary_not_an_object",
       .command = "resume",
       .input = Input::kFolder,
       .files = {{"config.resolved.toml", "name = \"x\"\n"}, {"summary.json", "[1, 2]\n"}},
       .expect = {"summary.json"},
       .file = "summary.json"},
      {.name = "resume_without_checkpoint",
       .command = "resume",
       .input = Input::kFolder,
       .files = {{"config.resolved.toml", "name = \"x\"\n"}},
       .expect = {"no checkpoint folder"},
       .file = "checkpoint"},
  };
}
#pragma GCC diagnostic pop

const fs::path& scratch_root() {
  static const fs::path root = [] {
    const fs::path r = talus_test::scratch_path("talus_bad_input");
    fs::remove_all(r);
    fs::create_directories(r);
    return r;
  }();
  return root;
}

// The folder's entries, recursively, as relative paths.
std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out.insert(fs::relative(e.path(), dir).string());
  return out;
}

std::size_t line_of(const std::string& text, const std::string& what) {
  const auto pos = text.find(what);
  if (pos == std::string::npos) return 0;
  std::size_t line = 1;
  for (std::size_t i = 0; i < pos; ++i) line += text[i] == '\n';
  return line;
}

// Runs the row and returns what it got wrong (empty when it behaves as the row says).
std::vector<std::string> check(const Row& row) {
  std::vector<std::string> problems;
  const fs::path dir = scratch_root() / row.name;
  fs::create_directories(dir);
  const char* ext = row.command == "run" ? "case.toml" : row.command == "fea" ? "spec.toml" : "lab.toml";
  fs::path input = row.command == "resume" ? dir / "result" : dir / ext;
  switch (row.input) {
    case Input::kText:
      std::ofstream(input, std::ios::binary) << row.content;
      break;
    case Input::kMissing:
      break;
    case Input::kDirectory:
      fs::create_directories(input);
      break;
    case Input::kFolder:
      fs::create_directories(input);
      for (const auto& [name, text] : row.files) std::ofstream(input / name, std::ios::binary) << text;
      break;
    case Input::kPath:
      input = row.content;
      break;
  }
  const fs::path out = dir / "out";
  std::string args = row.command + " '" + input.string() + "'";
  if (row.command == "run") args += " --out '" + out.string() + "' --quiet";
  if (row.command == "fea") args += " --out '" + out.string() + "' --quiet";
  if (row.command == "calibrate") args += " --out '" + out.string() + "' --quiet --no-plot";
  if (row.command == "resume") args += " --quiet";
  if (!row.args.empty()) args += " " + row.args;
  const std::set<std::string> before = listing(input);
  // A bound on the time, so that a row the loader wrongly accepts fails instead of running a whole case.
  const std::string cmd = "timeout 60 " + std::string(TALUS_BIN) + " " + args + " >'" +
                          (dir / "stdout").string() + "' 2>'" + (dir / "stderr").string() + "'";
  const int status = std::system(cmd.c_str());
  const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const std::string err = slurp(dir / "stderr");
  const std::string out_text = slurp(dir / "stdout");
  if (rc != row.exit_code)
    problems.push_back("exit status " + std::to_string(rc) + ", expected " + std::to_string(row.exit_code) +
                       "; stderr: " + err);
  if (!out_text.empty()) problems.push_back("wrote to stdout: " + out_text);
  if (row.exit_code == 0) {
    if (!err.empty()) problems.push_back("wrote to stderr with --quiet: " + err);
    if (!fs::exists(out / "result.json")) problems.push_back("no result.json in the output folder");
    return problems;
  }
  if (count_lines(err) != 1 || err.back() != '\n')
    problems.push_back("stderr is not exactly one line: '" + err + "'");
  const std::string prefix = "talus: error: ";
  std::string file = row.file.empty()              ? input.string()
                     : row.input == Input::kFolder ? (input / row.file).string()
                                                   : row.file;
  const std::string& text = row.input == Input::kFolder ? row.files.front().second : row.content;
  const std::size_t line = row.at.empty() ? 0 : line_of(text, row.at);
  if (!row.at.empty() && line == 0) problems.push_back("the row's `at` text is not in its content");
  const std::string location = prefix + file + (line ? ":" + std::to_string(line) : std::string{}) + ": ";
  if (err.rfind(location, 0) != 0)
    problems.push_back("message does not start with '" + location + "': " + err);
  for (const std::string& e : row.expect) {
    if (err.find(e) == std::string::npos) problems.push_back("message lacks '" + e + "': " + err);
  }
  if (row.command == "resume") {
    if (listing(input) != before) problems.push_back("the folder given to resume was changed");
  } else if (!listing(out).empty()) {
    problems.push_back("files were written to the output folder " + out.string());
  }
  return problems;
}

class BadInput : public ::testing::TestWithParam<Row> {};

TEST_P(BadInput, ExitsTwoWithOneLineAndWritesNothing) {
  const Row& row = GetParam();
  const std::vector<std::string> problems = check(row);
  if (row.known_bug.empty()) {
    for (const std::string& p : problems) ADD_FAILURE() << row.name << ": " << p;
  } else if (problems.empty()) {
    ADD_FAILURE() << row.name << " now passes: remove its known_bug mark (" << row.known_bug << ")";
  } else {
    std::cout << "[ KNOWN BUG ] " << row.name << ": " << row.known_bug << "\n";
    for (const std::string& p : problems) std::cout << "              " << p << "\n";
  }
}

INSTANTIATE_TEST_SUITE_P(Table, BadInput, ::testing::ValuesIn(rows()),
                         [](const ::testing::TestParamInfo<Row>& p) { return p.param.name; });

// The scratch folders stay for a look when something failed.
class RemoveScratchOnSuccess : public ::testing::Environment {
 public:
  void TearDown() override {
    if (!::testing::UnitTest::GetInstance()->Failed()) fs::remove_all(scratch_root());
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new RemoveScratchOnSuccess);

TEST(BadInputTable, RowNamesAreUnique) {
  std::set<std::string> names;
  for (const Row& r : rows()) EXPECT_TRUE(names.insert(r.name).second) << r.name;
}

}  // namespace
