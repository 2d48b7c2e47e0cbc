// The snapshot series of a run (io/vtk_writer.hpp) on a world of two squares: the particles file holds
// every declared array with one value per particle (the motion fields as given), series.pvd numbers the
// snapshots 0, 1, 2 across stages, series_shear.pvd lists only the loading stage's with the axial strain
// as time value, snapshots.csv one row each, and a series restored from its records writes the same index.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "geometry/polygon.hpp"
#include "io/vtk_writer.hpp"
#include "scratch.hpp"

using namespace talus;
namespace fs = std::filesystem;

namespace {

dem::World two_squares() {
  dem::Particles p;
  for (int k = 0; k < 2; ++k) {
    dem::NewParticle n;
    n.shape_world = rectangle(0.01, 0.01, {0.02 * k, 0.0});
    n.id = k;
    dem::append_particle(p, n, 2500.0, 0.01);
  }
  return dem::World(dem::DemParams{}, std::move(p));
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> timesteps(const std::string& pvd) {
  std::vector<std::string> t;
  const std::regex ds("timestep=\"([^\"]*)\" part=\"0\"");
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), ds); it != std::sregex_iterator(); ++it)
    t.push_back((*it)[1]);
  return t;
}

}  // namespace

TEST(VtkSeries, ParticlesFileDeclaresEveryArrayForEachParticle) {
  const dem::World w = two_squares();
  const analysis::ParticleMotion m{{Vec2{1e-3, -2e-3}, Vec2{}}, {0.25, 0.0}};
  const std::string f = io::particles_vtp(w, {"shear", true, 0.015}, &m);
  EXPECT_NE(f.find("NumberOfPolys=\"2\""), std::string::npos);
  for (const char* name : {"id", "generation", "broken", "boundary", "stress", "mean_stress", "velocity",
                           "displacement", "rotation", "step", "time_s", "axial_strain"})
    EXPECT_NE(f.find(std::string("Name=\"") + name + "\""), std::string::npos) << name;
  // Outside the loading stage the file has no strain.
  EXPECT_EQ(io::particles_vtp(w, {"confining", false, 0.0}, nullptr).find("axial_strain"), std::string::npos);
}

TEST(VtkSeries, SeriesFilesNumberAllSnapshotsAndTimeTheLoadingStageByStrain) {
  const fs::path dir = talus_test::scratch_path("talus_test_vtk_series");
  fs::remove_all(dir);
  const dem::World w = two_squares();
  io::VtkSeries s(dir);
  s.write(w, {"confining", false, 0.0}, nullptr);
  s.write(w, {"shear", true, 0.0}, nullptr);
  s.write(w, {"shear", true, 0.0125}, nullptr);
  EXPECT_EQ(timesteps(slurp(dir / "series.pvd")), (std::vector<std::string>{"0", "1", "2"}));
  const std::string shear = slurp(dir / "series_shear.pvd");
  EXPECT_EQ(timesteps(shear), (std::vector<std::string>{"0", "0.0125"}));
  EXPECT_NE(shear.find("file=\"particles_000002.vtp\""), std::string::npos);
  EXPECT_EQ(shear.find("particles_000000.vtp"), std::string::npos);
  const std::string csv = slurp(dir / "snapshots.csv");
  EXPECT_EQ(csv,
            "snapshot,step,time_s,stage,axial_strain,particles_file,contacts_file\n"
            "0,0,0,confining,,particles_000000.vtp,contacts_000000.vtp\n"
            "1,0,0,shear,0,particles_000001.vtp,contacts_000001.vtp\n"
            "2,0,0,shear,0.0125,particles_000002.vtp,contacts_000002.vtp\n");
  for (const char* f : {"particles_000002.vtp", "contacts_000002.vtp"}) EXPECT_TRUE(fs::exists(dir / f));
  // A series continued from its records (a resume) writes the same index on.
  const fs::path again = talus_test::scratch_path("talus_test_vtk_series_resumed");
  fs::remove_all(again);
  io::VtkSeries r(again);
  r.restore({s.records().begin(), s.records().begin() + 2});
  r.write(w, {"shear", true, 0.0125}, nullptr);
  EXPECT_EQ(slurp(again / "snapshots.csv"), csv);
  EXPECT_EQ(slurp(again / "series_shear.pvd"), shear);
  fs::remove_all(dir);
  fs::remove_all(again);
}
