// ES-FEM experiment (disabled; not a regression test). The crushed box of
// Crusher.CrushedBoxKeepsItsBookkeeping, with the DEM's FE model chosen by ESFEM_DEM:
//   cst (default) | es (edge_smoothing, D B u) | es_mean (edge_smoothing, edge-mean recovery) |
//   es_area (edge_smoothing, A_k-weighted recovery) | cst_mean (CST stiffness, edge-mean recovery)
// It prints the run's break and veto counts. With ESFEM_EVERY = n > 0 it also analyses, every n steps
// of the compression stage, every particle the crusher would analyse (free, >= 2 contacts) under its
// current contact loads with all five models on the same body, and reports per model: how often the
// criterion is met, how often that split would be vetoed and why, Rat, the plastic elements' distance
// from the contacts, the smaller fragment's min Feret width. ESFEM_CSV names a per-analysis CSV,
// ESFEM_DUMP a CSV of element safety factors for the first disagreements.
//   OMP_NUM_THREADS=1 ESFEM_DEM=cst ESFEM_EVERY=10 build/bin/test_crusher_box
//     --gtest_also_run_disabled_tests --gtest_filter='EsfemExperiment.*'
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <string>

#include "breakage/analyse.hpp"
#include "core/rng.hpp"
#include "coupling/crusher.hpp"
#include "geometry/polygon.hpp"
#include "geometry/split.hpp"
#include "io/case_config.hpp"
#include "protocols/run.hpp"

using namespace talus;
using namespace talus::coupling;
using namespace talus::protocols;

namespace {

constexpr int kModels = 5;
const char* kName[kModels] = {"cst", "es", "es_mean", "es_area", "cst_mean"};

fem::BodyModelOptions variant(fem::BodyModelOptions o, int m) {
  o.edge_smoothing = m >= 1 && m <= 3;
  o.stress_recovery = m == 2 || m == 4 ? fem::StressRecovery::kEdgeMean
                      : m == 3         ? fem::StressRecovery::kEdgeAreaWeighted
                                       : fem::StressRecovery::kCompatible;
  return o;
}

int model_index(const char* s) {
  for (int m = 0; m < kModels; ++m)
    if (s && std::string(s) == kName[m]) return m;
  return 0;
}

double mean(double sum, long n) {
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

double seg_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double l2 = length_squared(e);
  const double t = l2 > 0 ? std::clamp(dot(p - a, e) / l2, 0.0, 1.0) : 0.0;
  return length(a + t * e - p);
}

struct Tally {
  long analysed = 0, breaks = 0, ok = 0, veto_size = 0, veto_vertices = 0, veto_nocut = 0;
  double rat_sum = 0;  // over analysed with n_plastic > 0
  long with_plastic = 0;
  double near_sum = 0;       // over breaking: fraction of plastic elements within 0.15 size of a contact
  double dist_sum = 0;       // over breaking: mean plastic distance to the nearest contact / size
  double frag_sum = 0;       // over breaking with a cut: smaller fragment's min Feret / parent size
  double area_frac_sum = 0;  // over breaking with a cut: smaller fragment area / parent area
  long cuts = 0;
};

struct Paired : Observer {
  Case c;
  int every = 0;
  std::map<std::int64_t, std::array<std::unique_ptr<fem::BodyModel>, kModels>> models;
  breakage::Scratch scratch;
  Tally t[kModels];
  long both_break[kModels] = {};  // model m breaks with ok split AND cst breaks with ok split
  long only_cst_ok[kModels] = {}, only_m_ok[kModels] = {};
  long samples = 0;
  std::FILE* csv = nullptr;
  std::FILE* dump = nullptr;
  int dumped = 0;
  std::vector<breakage::ContactLoad> loads;

  void on_step(const dem::World& w, const StepInfo& info) override {
    if (every <= 0 || info.stage != "compression" || w.step_count() % every != 0) return;
    ++samples;
    const dem::Particles& p = w.particles();
    const std::size_t n = p.size_n();
    std::vector<std::vector<breakage::ContactLoad>> per(n);
    auto add = [&](std::uint32_t i, const dem::ContactGeometry& g, Vec2 force) {
      const double cs = std::cos(p.angle[i]), sn = -std::sin(p.angle[i]);
      auto local = [&](Vec2 x) { return rotate(x - p.position[i], cs, sn); };
      per[i].push_back({local(g.point), rotate(force, cs, sn), local(g.zone_a), local(g.zone_b)});
    };
    // The crusher's order: particle contacts in list order, then wall contacts.
    for (const dem::Contact& k : w.contacts()) {
      add(k.j, k.geom, k.force);
      add(k.i, k.geom, -k.force);
    }
    for (const dem::WallContact& k : w.wall_contacts()) add(k.i, k.geom, k.force);
    for (std::uint32_t i = 0; i < n; ++i) {
      if (p.motion[i] != dem::Motion::kFree) continue;
      if (static_cast<int>(per[i].size()) < c.breakage.min_contacts) continue;
      auto& ms = models[p.id[i]];
      if (!ms[0]) {
        try {
          for (int m = 0; m < kModels; ++m)
            ms[m] = std::make_unique<fem::BodyModel>(p.local(i), variant(c.breakage.model, m));
        } catch (const std::exception&) {
          for (auto& q : ms) q.reset();
          continue;
        }
      }
      bool ok_m[kModels] = {};
      breakage::BreakageDecision dec[kModels];
      std::vector<double> sfs[kModels];
      for (int m = 0; m < kModels; ++m) {
        const breakage::BreakageDecision d = breakage::analyse(*ms[m], per[i], c.breakage.params, scratch);
        dec[m] = d;
        if (dump) sfs[m] = scratch.elements.sf;
        Tally& tl = t[m];
        if (!d.analysed) continue;
        ++tl.analysed;
        if (d.n_plastic > 0) ++tl.with_plastic, tl.rat_sum += d.rat;
        double frag = -1, afrac = -1, near = -1, dist = -1;
        int verdict = 0;  // 0 no break, 1 ok, 2 size veto, 3 vertex veto, 4 no cut
        if (d.breaks && d.line) {
          ++tl.breaks;
          // plastic elements' distance to the nearest contact zone
          double nsum = 0, dsum = 0;
          int np = 0;
          const auto& sf = scratch.elements.sf;
          for (int e = 0; e < ms[m]->n_elements(); ++e) {
            if (!(sf[e] < 1.0)) continue;
            double dm = std::numeric_limits<double>::infinity();
            for (const auto& ld : per[i])
              dm = std::min(dm, seg_distance(ms[m]->centroids()[e], ld.zone_a, ld.zone_b));
            dm /= p.size[i];
            dsum += dm;
            nsum += dm < 0.15 ? 1 : 0;
            ++np;
          }
          near = np ? nsum / np : 0;
          dist = np ? dsum / np : 0;
          tl.near_sum += near;
          tl.dist_sum += dist;
          const double cs = std::cos(p.angle[i]), sn = std::sin(p.angle[i]);
          const Vec2 point = rotate(d.line->point, cs, sn) + p.position[i];
          const Vec2 dir = rotate(d.line->direction, cs, sn);
          const auto cut = split_by_line(p.world(i), point, dir);
          if (!cut) {
            ++tl.veto_nocut;
            verdict = 4;
          } else {
            const double fa = min_feret_width(cut->left), fb = min_feret_width(cut->right);
            frag = std::min(fa, fb) / p.size[i];
            afrac = std::min(area(cut->left), area(cut->right)) / p.area[i];
            tl.frag_sum += frag;
            tl.area_frac_sum += afrac;
            ++tl.cuts;
            if (std::min(fa, fb) < c.breakage.min_fragment_size) {
              ++tl.veto_size;
              verdict = 2;
            } else if (static_cast<int>(cut->left.size()) > c.breakage.max_vertices ||
                       static_cast<int>(cut->right.size()) > c.breakage.max_vertices) {
              ++tl.veto_vertices;
              verdict = 3;
            } else {
              ++tl.ok;
              verdict = 1;
              ok_m[m] = true;
            }
          }
        }
        if (csv)
          std::fprintf(csv, "%lld,%lld,%s,%zu,%d,%d,%.5f,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4e,%.4f,%d,%.4e\n",
                       static_cast<long long>(w.step_count()), static_cast<long long>(p.id[i]), kName[m],
                       per[i].size(), d.n_elements, d.n_plastic, d.rat, d.breaks ? 1 : 0, verdict, frag,
                       afrac, near, dist, p.size[i], d.first.sf, static_cast<int>(d.first.mode),
                       d.first.centroid.x);
      }
      for (int m = 1; m < kModels; ++m) {
        if (ok_m[0] && ok_m[m]) ++both_break[m];
        if (ok_m[0] && !ok_m[m]) ++only_cst_ok[m];
        if (!ok_m[0] && ok_m[m]) ++only_m_ok[m];
      }
      // Dump the first few cases where the CST breaks with a good split and ES (D B u) is vetoed.
      if (dump && dumped < 6 && ok_m[0] && dec[1].breaks && !ok_m[1]) {
        ++dumped;
        const auto& mdl = *ms[0];
        for (std::size_t q = 0; q < per[i].size(); ++q)
          std::fprintf(dump, "load,%d,%lld,%zu,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e\n", dumped,
                       static_cast<long long>(w.step_count()), q, per[i][q].point.x, per[i][q].point.y,
                       per[i][q].force.x, per[i][q].force.y, per[i][q].zone_a.x, per[i][q].zone_a.y,
                       per[i][q].zone_b.x, per[i][q].zone_b.y);
        for (int m = 0; m < kModels; ++m)
          if (dec[m].line)
            std::fprintf(dump, "line,%d,%s,%.6e,%.6e,%.6e,%.6e,%.4f\n", dumped, kName[m],
                         dec[m].line->point.x, dec[m].line->point.y, dec[m].line->direction.x,
                         dec[m].line->direction.y, dec[m].rat);
        for (int e = 0; e < mdl.n_elements(); ++e) {
          const auto& tri = mdl.mesh().elements[e];
          std::fprintf(dump, "elem,%d,%d", dumped, e);
          for (int v = 0; v < 3; ++v)
            std::fprintf(dump, ",%.6e,%.6e", mdl.mesh().nodes[tri[v]].x, mdl.mesh().nodes[tri[v]].y);
          for (int m = 0; m < kModels; ++m) std::fprintf(dump, ",%.4e", sfs[m][e]);
          std::fprintf(dump, "\n");
        }
      }
    }
  }
};

}  // namespace

TEST(EsfemExperiment, DISABLED_CrushedBox) {
  omp_set_num_threads(1);
  // ESFEM_SEED and ESFEM_N override the sample's seed (1) and particle count (60).
  const std::string seed = std::getenv("ESFEM_SEED") ? std::getenv("ESFEM_SEED") : "1";
  const std::string np = std::getenv("ESFEM_N") ? std::getenv("ESFEM_N") : "60";
  Case c = io::load_case(TALUS_EXAMPLES "/crush_box.toml",
                         {"sample.n_particles=" + np, "test.axial_strain_max=0.06", "sample.seed=" + seed})
               .value;
  const int dem_model = model_index(std::getenv("ESFEM_DEM"));
  c.breakage.model = variant(c.breakage.model, dem_model);
  dem::World w = build_world(c);
  struct Obs : Paired {
    std::vector<BreakEvent> events;
    void on_breaks(const dem::World&, const std::vector<BreakEvent>& ev) override {
      events.insert(events.end(), ev.begin(), ev.end());
    }
  } obs;
  obs.c = c;
  obs.every = std::getenv("ESFEM_EVERY") ? std::atoi(std::getenv("ESFEM_EVERY")) : 0;
  if (const char* f = std::getenv("ESFEM_CSV")) {
    obs.csv = std::fopen(f, "w");
    std::fprintf(obs.csv,
                 "step,id,model,contacts,elements,plastic,rat,breaks,verdict,frag_feret_rel,frag_area_rel,"
                 "plastic_near_frac,plastic_dist_rel,size,first_sf,first_mode,first_x\n");
  }
  if (const char* f = std::getenv("ESFEM_DUMP")) obs.dump = std::fopen(f, "w");
  const RunOutcome out = run_case(c, w, obs);
  std::printf("seed %s n %s ", seed.c_str(), np.c_str());
  std::printf("DEM model %s: completed %d steps %lld breaks %lld vetoed particles %lld mesh failures %lld\n",
              kName[dem_model], out.completed, static_cast<long long>(out.steps),
              static_cast<long long>(out.n_break_events), static_cast<long long>(out.n_vetoed_splits),
              static_cast<long long>(out.n_mesh_failures));
  for (const auto& e : obs.events)
    std::printf("  break step %lld parent %lld gen %d rat %.3f mode %d sf %.3g areas %.3g / %.3g\n",
                static_cast<long long>(e.step), static_cast<long long>(e.parent_id), e.generation, e.rat,
                static_cast<int>(e.first_mode), e.first_sf, e.area_a / e.area_parent,
                e.area_b / e.area_parent);
  if (obs.every > 0) {
    std::printf("paired analyses every %d compression steps, %ld samples\n", obs.every, obs.samples);
    std::printf(
        "| model | analysed | meets Rat_F | split ok | vetoed: size | vertices | no cut | mean Rat "
        "(plastic>0) "
        "| plastic within 0.15 size of a contact | mean plastic dist/size | smaller fragment Feret/size "
        "| smaller fragment area share |\n");
    for (int m = 0; m < kModels; ++m) {
      const Tally& tl = obs.t[m];
      std::printf("| %s | %ld | %ld | %ld | %ld | %ld | %ld | %.3f | %.3f | %.3f | %.3f | %.3f |\n", kName[m],
                  tl.analysed, tl.breaks, tl.ok, tl.veto_size, tl.veto_vertices, tl.veto_nocut,
                  mean(tl.rat_sum, tl.with_plastic), mean(tl.near_sum, tl.breaks),
                  mean(tl.dist_sum, tl.breaks), mean(tl.frag_sum, tl.cuts), mean(tl.area_frac_sum, tl.cuts));
    }
    for (int m = 1; m < kModels; ++m)
      std::printf("ok splits vs cst: %s both %ld, cst only %ld, %s only %ld\n", kName[m], obs.both_break[m],
                  obs.only_cst_ok[m], kName[m], obs.only_m_ok[m]);
  }
  if (obs.csv) std::fclose(obs.csv);
  if (obs.dump) std::fclose(obs.dump);
}

namespace {

// The bodies and load sets of `talus bench --scenario fea-check` (apps/talus/bench_fea.cpp): 6-vertex
// particles about 1 cm across, 3 to 5 contacts pressing inward over 4 % of the perimeter, 1-6 kN.
Polygon fea_particle(Rng& rng) {
  const double aspect = rng.uniform(0.6, 1.0), rot = rng.uniform(0.0, std::numbers::pi);
  Polygon p;
  for (int i = 0; i < 6; ++i) {
    const double a = 2.0 * std::numbers::pi * (i + rng.uniform(-0.3, 0.3)) / 6.0;
    const Vec2 v{0.005 * std::cos(a), 0.005 * aspect * std::sin(a)};
    p.push_back(rotate(v, std::cos(rot), std::sin(rot)));
  }
  p = make_ccw(p);
  const Vec2 c = centroid(p);
  for (Vec2& v : p) v -= c;
  return p;
}

std::vector<breakage::ContactLoad> fea_contacts(const fem::BodyModel& m, Rng& rng) {
  const int n = rng.uniform_int(3, 5);
  std::vector<breakage::ContactLoad> cs;
  const double per = m.boundary().perimeter();
  for (int k = 0; k < n; ++k) {
    const double s = per * (k + rng.uniform(0.1, 0.9)) / n;
    const Vec2 a = m.boundary().point(s - 0.02 * per), b = m.boundary().point(s + 0.02 * per);
    const Vec2 inward = perp(normalized(b - a));
    const Vec2 f = rng.uniform(1e3, 6e3) * normalized(inward + rng.uniform(-0.3, 0.3) * normalized(b - a));
    cs.push_back({0.5 * (a + b) + 1e-5 * inward, f, a, b});
  }
  return cs;
}

}  // namespace

// Paired analyses on the fea-check bodies and loads, every model, paper supports (the bench's default):
// share of checks meeting Rat_F, mean Rat, share of those whose split the crusher would allow at a
// comminution limit of 1/20 of the particle size (0.5 mm of the crush box's 2-4 mm scaled to these 1 cm
// bodies), and agreement with the CST.
//   OMP_NUM_THREADS=1 build/bin/test_crusher_box --gtest_also_run_disabled_tests
//     --gtest_filter='EsfemExperiment.DISABLED_FeaCheckBodies'
TEST(EsfemExperiment, DISABLED_FeaCheckBodies) {
  const int n_particles = 256, n_sets = 32;
  fem::BodyModelOptions base;
  base.mesh.target_elements = 200;
  Rng rng(2011);
  long meets[kModels] = {}, ok[kModels] = {}, agree[kModels] = {}, checks = 0;
  double rat[kModels] = {}, near[kModels] = {}, seconds[kModels] = {}, build_s[kModels] = {},
         bytes[kModels] = {};
  long near_n[kModels] = {};
  breakage::Scratch scratch;
  breakage::BreakageParams params;
  for (int p = 0; p < n_particles; ++p) {
    const Polygon poly = fea_particle(rng);
    std::array<std::unique_ptr<fem::BodyModel>, kModels> ms;
    for (int m = 0; m < kModels; ++m) {
      const auto t0 = std::chrono::steady_clock::now();
      ms[m] = std::make_unique<fem::BodyModel>(poly, variant(base, m));
      build_s[m] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      bytes[m] += static_cast<double>(ms[m]->memory_bytes());
    }
    const double size = min_feret_width(poly);
    for (int k = 0; k < n_sets; ++k) {
      const auto cs = fea_contacts(*ms[0], rng);
      ++checks;
      bool b0 = false;
      for (int m = 0; m < kModels; ++m) {
        const auto t0 = std::chrono::steady_clock::now();
        const breakage::BreakageDecision d = breakage::analyse(*ms[m], cs, params, scratch);
        seconds[m] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        rat[m] += d.rat;
        if (m == 0) b0 = d.breaks;
        agree[m] += d.breaks == b0 ? 1 : 0;
        if (!d.breaks || !d.line) continue;
        ++meets[m];
        int np = 0, nn = 0;
        for (int e = 0; e < ms[m]->n_elements(); ++e) {
          if (!(scratch.elements.sf[e] < 1.0)) continue;
          double dm = std::numeric_limits<double>::infinity();
          for (const auto& ld : cs)
            dm = std::min(dm, seg_distance(ms[m]->centroids()[e], ld.zone_a, ld.zone_b));
          ++np;
          nn += dm < 0.15 * size ? 1 : 0;
        }
        near[m] += np ? static_cast<double>(nn) / np : 0.0;
        ++near_n[m];
        const auto cut = split_by_line(poly, d.line->point, d.line->direction);
        if (cut && std::min(min_feret_width(cut->left), min_feret_width(cut->right)) >= size / 20) ++ok[m];
      }
    }
  }
  std::printf("fea-check bodies: %d particles x %d load sets, paper supports\n", n_particles, n_sets);
  std::printf(
      "| model | meets Rat_F | mean Rat | same decision as cst | split allowed (of those meeting) |"
      " plastic within 0.15 size of a contact | full analysis, us | model build, ms | model memory, kB |\n");
  for (int m = 0; m < kModels; ++m)
    std::printf("| %s | %.1f %% | %.3f | %.1f %% | %.1f %% | %.3f | %.1f | %.2f | %.0f |\n", kName[m],
                100 * mean(static_cast<double>(meets[m]), checks), mean(rat[m], checks),
                100 * mean(static_cast<double>(agree[m]), checks),
                100 * mean(static_cast<double>(ok[m]), meets[m]), mean(near[m], near_n[m]),
                1e6 * mean(seconds[m], checks), 1e3 * build_s[m] / n_particles,
                bytes[m] / n_particles / 1024);
}

// Which model's plastic share at ~200 elements is nearest the converged one? The fea-check bodies and
// loads again (fewer), Rat counted by area (so it has a mesh-independent limit, the plastic area share),
// against a reference of the CST and the edge-smoothed model with edge-mean recovery at ~3200 elements.
//   OMP_NUM_THREADS=1 build/bin/test_crusher_box --gtest_also_run_disabled_tests
//     --gtest_filter='EsfemExperiment.DISABLED_FeaCheckConvergence'
TEST(EsfemExperiment, DISABLED_FeaCheckConvergence) {
  for (bool by_area : {true, false}) {
    const int n_particles = 60, n_sets = 8, fine = 3200;
    fem::BodyModelOptions base;
    base.mesh.target_elements = 200;
    fem::BodyModelOptions fine_opt = base;
    fine_opt.mesh.target_elements = fine;
    fine_opt.stress_influence = false;
    Rng rng(2011);
    breakage::Scratch scratch;
    breakage::BreakageParams params;
    params.count_by_area = by_area;
    double bias[kModels] = {}, abs_err[kModels] = {}, ref_gap = 0.0;
    long agree[kModels] = {}, n = 0, ref_breaks = 0, breaks[kModels] = {};
    for (int p = 0; p < n_particles; ++p) {
      const Polygon poly = fea_particle(rng);
      std::array<std::unique_ptr<fem::BodyModel>, kModels> ms;
      for (int m = 0; m < kModels; ++m) ms[m] = std::make_unique<fem::BodyModel>(poly, variant(base, m));
      const fem::BodyModel ref_cst(poly, variant(fine_opt, 0)), ref_es(poly, variant(fine_opt, 2));
      for (int k = 0; k < n_sets; ++k) {
        const auto cs = fea_contacts(*ms[0], rng);
        const double r1 = breakage::analyse(ref_cst, cs, params, scratch).rat;
        const double r2 = breakage::analyse(ref_es, cs, params, scratch).rat;
        const double ref = 0.5 * (r1 + r2);
        ref_gap += std::abs(r1 - r2);
        const bool ref_break = ref >= params.rat_f;
        ref_breaks += ref_break ? 1 : 0;
        ++n;
        for (int m = 0; m < kModels; ++m) {
          const breakage::BreakageDecision d = breakage::analyse(*ms[m], cs, params, scratch);
          bias[m] += d.rat - ref;
          abs_err[m] += std::abs(d.rat - ref);
          agree[m] += d.breaks == ref_break ? 1 : 0;
          breaks[m] += d.breaks ? 1 : 0;
        }
      }
    }
    const double dn = static_cast<double>(n);
    std::printf("Rat by %s. ", by_area ? "area" : "count");
    std::printf(
        "fea-check bodies, %d x %d load sets, Rat at 200 elements vs the mean of CST and ES "
        "(edge-mean) at %d elements (their mean |gap| %.4f; reference breaks %.1f %%)\n",
        n_particles, n_sets, fine, ref_gap / dn, 100.0 * static_cast<double>(ref_breaks) / dn);
    std::printf("| model | Rat - reference: mean | mean abs | breaks | same decision as the reference |\n");
    for (int m = 0; m < kModels; ++m)
      std::printf("| %s | %+.4f | %.4f | %.1f %% | %.1f %% |\n", kName[m], bias[m] / dn, abs_err[m] / dn,
                  100.0 * static_cast<double>(breaks[m]) / dn, 100.0 * static_cast<double>(agree[m]) / dn);
  }
}
