// Monte Carlo runs: determinism, statistics against closed forms, reliability logic, the HDF5
// file, and bad input.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <filesystem>
#include <thread>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/kernels.hpp"
#include "h2vtol/engine/evaluation/sample.hpp"
#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/io/results_file.hpp"
#include "h2vtol/engine/uq/sampler.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/error.hpp"
#include "h2vtol/numerics/random.hpp"
#include "test_support.hpp"

namespace h2vtol {
namespace {

const std::string kSeed = std::string(H2VTOL_SOURCE_DIR) + "/studies/seed_example.toml";

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("h2vtol_" + name)).string();
}

// The seed example plus a [study] table and extra TOML (distributions).
Study seed_study(const std::string& study_table, const std::string& extra = "",
                 const std::vector<Override>& overrides = {}) {
  std::string text = "[study]\nname = \"t\"\n" + study_table + "\n" + extra;
  return parse_study(text, "test.toml", overrides);
}

template <class T>
std::vector<T> read_dataset(const std::string& file, const std::string& path, hid_t mem_type) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0) << path;
  const hid_t space = H5Dget_space(d);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<T> out(static_cast<size_t>(n));
  H5Dread(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return out;
}

bool has_string_attribute(const std::string& file, const std::string& object, const std::string& name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const htri_t ok = H5Aexists_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT);
  H5Fclose(f);
  return ok > 0;
}

// Reliability study varying only the fuel cell efficiency, uniform on [a, b]: the mass and
// every power are fixed, so hydrogen used = c / eta with c = E / LHV (constant model, no
// battery share) and E[1 / eta] = ln(b / a) / (b - a).
const char* kEfficiencyOnly =
    "[fuel_cell]\nefficiency = { dist = \"uniform\", min = 0.45, max = 0.65, nominal = 0.55 }\n";

double mean_hydrogen_used_exact(const Study& s) {
  const NominalDesign d = size_nominal(s);
  const double energy_J = d.sizing.mission.energy_J;  // mass fixed: the same in every sample
  const double c = energy_J / kLhvH2_J_kg;
  const double a = 0.45, b = 0.65;
  return c * std::log(b / a) / (b - a);
}

TEST(Run, SameSeedIsBitIdenticalAtAnyThreadCountAndChunk) {
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml");
  const std::string a = temp_path("det_a.h5"), b = temp_path("det_b.h5");
  std::filesystem::remove(a);
  std::filesystem::remove(b);
  RunOptions o1;
  o1.samples = 5000;
  o1.threads = 1;
  o1.chunk = 1000;
  RunOptions o2 = o1;
  o2.threads = 2;
  o2.chunk = 777;
  run_study_to_file(s, o1, a);
  run_study_to_file(s, o2, b);
  for (const SampledField& sf : s.sampled) {
    EXPECT_EQ(read_dataset<double>(a, "/inputs/" + sf.path, H5T_NATIVE_DOUBLE),
              read_dataset<double>(b, "/inputs/" + sf.path, H5T_NATIVE_DOUBLE))
        << sf.path;
  }
  for (int k = 0; k < kOutputCount; ++k) {
    const std::string p = "/outputs/" + std::string(output_name(k));
    EXPECT_EQ(read_dataset<double>(a, p, H5T_NATIVE_DOUBLE), read_dataset<double>(b, p, H5T_NATIVE_DOUBLE)) << p;
  }
  EXPECT_EQ(read_dataset<uint8_t>(a, "/status", H5T_NATIVE_UINT8),
            read_dataset<uint8_t>(b, "/status", H5T_NATIVE_UINT8));
  EXPECT_EQ(read_dataset<uint32_t>(a, "/failure_modes", H5T_NATIVE_UINT32),
            read_dataset<uint32_t>(b, "/failure_modes", H5T_NATIVE_UINT32));
}

TEST(Run, SampleValuesDependOnlyOnSeedAndIndex) {
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml");
  std::vector<int> all;
  for (size_t k = 0; k < s.sampled.size(); ++k) all.push_back(static_cast<int>(k));
  const StudySampler x(s, all, 1000, 42), y(s, all, 1000, 42), z(s, all, 1000, 43);
  std::vector<double> vx(all.size()), vy(all.size()), vz(all.size());
  x.draw(123, vx.data());
  y.draw(123, vy.data());
  z.draw(123, vz.data());
  EXPECT_EQ(vx, vy);
  EXPECT_NE(vx, vz);  // a different seed gives different samples
  x.draw(124, vy.data());
  EXPECT_NE(vx, vy);
}

TEST(Run, MeanHydrogenUsedMatchesTheClosedFormForUniformEfficiency) {
  const Study s = seed_study("kind = \"reliability\"\n", kEfficiencyOnly);
  const double exact = mean_hydrogen_used_exact(s);
  RunOptions o;
  o.samples = 20000;
  const RunResult r = run_study(s, o);
  const OutputStatistics& used = r.outputs[static_cast<int>(Output::hydrogen_used_kg)];
  // Standard error: std(c / eta) / sqrt(N); 4 standard errors.
  const double se = used.moments.std() / std::sqrt(static_cast<double>(used.moments.count));
  EXPECT_NEAR(used.moments.mean, exact, 4.0 * se) << "se " << se;
  EXPECT_EQ(used.moments.count, 20000u);
}

TEST(Run, LatinHypercubeAndSobolBeatMonteCarloOnASmoothMean) {
  // RMS error of the mean hydrogen used over 8 seeds at N = 512.
  auto rms_error = [&](const char* sampler) {
    const Study s = seed_study(std::string("kind = \"reliability\"\nsampler = \"") + sampler + "\"\n",
                               kEfficiencyOnly);
    const double exact = mean_hydrogen_used_exact(s);
    double sum = 0.0;
    for (int seed = 1; seed <= 8; ++seed) {
      RunOptions o;
      o.samples = 512;
      o.has_seed = true;
      o.seed = static_cast<uint64_t>(seed);
      o.threads = 1;
      const RunResult r = run_study(s, o);
      const double e = r.outputs[static_cast<int>(Output::hydrogen_used_kg)].moments.mean - exact;
      sum += e * e;
    }
    return std::sqrt(sum / 8.0);
  };
  const double mc = rms_error("monte_carlo");
  const double lhs = rms_error("latin_hypercube");
  const double sobol = rms_error("sobol");
  EXPECT_LT(lhs, 0.5 * mc) << "mc " << mc << " lhs " << lhs;
  EXPECT_LT(sobol, 0.5 * mc) << "mc " << mc << " sobol " << sobol;
}

TEST(Run, LatinHypercubeStratifiesEveryDimension) {
  // study.replicates = 8 (the default): sample i is point i / 8 of replicate i % 8, each
  // replicate a Latin hypercube of n = 1000 / 8 = 125 points, hitting each of its 125 strata
  // once in every dimension.
  const Study s = seed_study("kind = \"reliability\"\nsampler = \"latin_hypercube\"\n",
                             "[fuel_cell]\nefficiency = { dist = \"uniform\", min = 0.01, max = 1 }\n"
                             "[rotor]\nfigure_of_merit = { dist = \"uniform\", min = 0.01, max = 1 }\n");
  const uint64_t n = 1000;
  const StudySampler sampler(s, {0, 1}, n, 5);
  ASSERT_EQ(sampler.replicates(), 8u);
  const uint64_t r = sampler.replicates(), points = n / r;
  std::vector<std::vector<int>> hits0(r, std::vector<int>(points, 0)), hits1 = hits0;
  for (uint64_t i = 0; i < n; ++i) {
    double v[2];
    sampler.draw(i, v);
    // uniform(a, 1) with a ~ 0: stratum = floor((v - a) / (1 - a) * points)
    const auto stratum = [&](double x) {
      return std::min<size_t>(static_cast<size_t>((x - 0.01) / (1 - 0.01) * static_cast<double>(points)), points - 1);
    };
    ++hits0[i % r][stratum(v[0])];
    ++hits1[i % r][stratum(v[1])];
  }
  for (uint64_t q = 0; q < r; ++q) {
    for (uint64_t k = 0; k < points; ++k) {
      EXPECT_EQ(hits0[q][k], 1) << "replicate " << q << " stratum " << k;
      EXPECT_EQ(hits1[q][k], 1) << "replicate " << q << " stratum " << k;
    }
  }
}

TEST(Run, RankCorrelationIsReproduced) {
  const Study s = seed_study(
      "kind = \"reliability\"\n",
      "[fuel_cell]\nefficiency = { dist = \"uniform\", min = 0.5, max = 0.6 }\n"
      "[rotor]\nfigure_of_merit = { dist = \"uniform\", min = 0.7, max = 0.8 }\n"
      "[[correlation]]\nfields = [\"fuel_cell.efficiency\", \"rotor.figure_of_merit\"]\nrank = 0.6\n");
  const uint64_t n = 200000;
  const StudySampler sampler(s, {0, 1}, n, 9);
  // For uniform margins the Spearman correlation is the Pearson correlation of the values.
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (uint64_t i = 0; i < n; ++i) {
    double v[2];
    sampler.draw(i, v);
    sx += v[0]; sy += v[1]; sxx += v[0] * v[0]; syy += v[1] * v[1]; sxy += v[0] * v[1];
  }
  const double dn = static_cast<double>(n);
  const double cov = sxy / dn - sx * sy / (dn * dn);
  const double r = cov / std::sqrt((sxx / dn - sx * sx / (dn * dn)) * (syy / dn - sy * sy / (dn * dn)));
  // Standard error of a correlation ~ (1 - r^2) / sqrt(n) = 0.64 / 447 = 0.0014; 4 of them.
  EXPECT_NEAR(r, 0.6, 0.0058);
  // Without the Spearman-to-Pearson conversion (Gaussian correlation 0.6 itself) the rank
  // correlation would be (6 / pi) asin(0.6 / 2) = 0.5824, 12 standard errors away.
  EXPECT_GT(std::abs(r - 6.0 / 3.14159265358979323846 * std::asin(0.3)), 0.0116);
}

TEST(Reliability, NominalSeedDesignWithItsReserveSucceeds) {
  const Study s = seed_study("kind = \"reliability\"\n");
  const NominalDesign d = size_nominal(s);
  const SampleResult r = fly_design(s, d);
  EXPECT_EQ(r.status, SampleStatus::success);
  EXPECT_EQ(r.failures, 0u);
  // margin = loaded - used x (1 + landing reserve 0.1); loaded = 1.4 x the hydrogen of the last
  // sizing pass, so the margin is close to (1.4 - 1.1) x used = 0.3 x used.
  const double used = r.outputs[static_cast<int>(Output::hydrogen_used_kg)];
  const double loaded = r.outputs[static_cast<int>(Output::hydrogen_loaded_kg)];
  const double margin = r.outputs[static_cast<int>(Output::hydrogen_margin_kg)];
  EXPECT_NEAR(margin, loaded - 1.1 * used, 1e-15);
  EXPECT_NEAR(margin, 0.3 * used, 0.01 * used);
  EXPECT_GT(margin, 0.0);
}

TEST(Reliability, UnderFuelledDesignFailsWithTheHydrogenBit) {
  const Study s = seed_study("kind = \"reliability\"\n");
  NominalDesign d = size_nominal(s);
  d.hydrogen_loaded_kg *= 0.5;  // half the hydrogen the sizing asked for
  const SampleResult r = fly_design(s, d);
  EXPECT_EQ(r.status, SampleStatus::criteria_failed);
  EXPECT_TRUE(r.failures & kFailHydrogen);
  EXPECT_LT(r.outputs[static_cast<int>(Output::hydrogen_margin_kg)], 0.0);
}

TEST(Reliability, HeadwindAboveAirspeedFailsWithTheWindBit) {
  const Study s = seed_study("kind = \"reliability\"\n");
  const NominalDesign d = size_nominal(s);
  ModelParams windy = s;
  windy.mission.wind.speed_m_s = 25.0;  // above the 20 m/s airspeed
  const SampleResult r = fly_design(windy, d);
  EXPECT_EQ(r.status, SampleStatus::mission_infeasible);
  EXPECT_TRUE(r.failures & kFailWind);
  for (double v : r.outputs) EXPECT_TRUE(std::isfinite(v));
}

TEST(Reliability, WeibullWindFailuresCarryTheWindBitInARun) {
  const Study s = seed_study("kind = \"reliability\"\n",
                             "[wind]\nspeed_m_s = { dist = \"weibull\", shape = 2, scale = 18, nominal = 0 }\n");
  RunOptions o;
  o.samples = 4000;
  const RunResult r = run_study(s, o);
  // P(V_wind >= 20) = exp(-(20/18)^2) = 0.291
  const double p_wind = std::exp(-std::pow(20.0 / 18.0, 2.0));
  const double share = static_cast<double>(r.failure_counts[5]) / 4000.0;
  EXPECT_NEAR(share, p_wind, 4.0 * std::sqrt(p_wind * (1 - p_wind) / 4000.0));
  EXPECT_EQ(r.status_counts[static_cast<int>(SampleStatus::mission_infeasible)], r.failure_counts[5]);
}

// The statistics of a run, every bit: what a resumed run must reproduce.
void expect_same_statistics(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.successes, b.successes);
  EXPECT_EQ(a.trials, b.trials);
  EXPECT_EQ(a.status_counts, b.status_counts);
  EXPECT_EQ(a.failure_counts, b.failure_counts);
  ASSERT_EQ(a.outputs.size(), b.outputs.size());
  for (size_t k = 0; k < a.outputs.size(); ++k) {
    const Moments &x = a.outputs[k].moments, &y = b.outputs[k].moments;
    EXPECT_EQ(x.count, y.count) << a.outputs[k].name;
    EXPECT_EQ(std::memcmp(&x.mean, &y.mean, sizeof x.mean), 0) << a.outputs[k].name;
    EXPECT_EQ(std::memcmp(&x.m2, &y.m2, sizeof x.m2), 0) << a.outputs[k].name;
    for (double p : {0.01, 0.5, 0.99}) {
      EXPECT_EQ(a.outputs[k].sketch.quantile(p), b.outputs[k].sketch.quantile(p))
          << a.outputs[k].name << " q" << p;
    }
  }
}

// A run stopped by its stop flag (what SIGINT / SIGTERM set) before any block, and one stopped
// while running, are resumed from their files to the statistics and rows of the uninterrupted
// run; nested rows count their inner flights again from p_success.
TEST(Run, StoppedRunResumesToTheUninterruptedStatistics) {
  for (const char* name : {"baseline", "nested"}) {
    const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/" + name + ".toml");
    RunOptions o;
    o.samples = std::string(name) == "nested" ? 40 : 300000;
    o.chunk = std::string(name) == "nested" ? 8000 : 1000;
    o.threads = 2;
    const std::string full = temp_path(std::string("resume_full_") + name + ".h5");
    const std::string cut = temp_path(std::string("resume_cut_") + name + ".h5");
    for (const std::string& p : {full, cut, cut + ".partial"}) std::filesystem::remove(p);
    const RunResult reference = run_study_to_file(s, o, full);
    ASSERT_FALSE(reference.interrupted);
    EXPECT_EQ(reference.completed, o.samples);

    std::atomic<bool> stop{true};  // stopped before the first block
    RunOptions stopped = o;
    stopped.stop = &stop;
    const RunResult none = run_study_to_file(s, stopped, cut);
    EXPECT_TRUE(none.interrupted);
    EXPECT_EQ(none.completed, 0u);
    ASSERT_TRUE(std::filesystem::exists(cut + ".partial"));
    EXPECT_FALSE(std::filesystem::exists(cut));

    // Resumed, then stopped again from another thread while it runs.
    RunResult second;
    {
      std::unique_ptr<ResultsFile> file = ResultsFile::resume(cut, 0.0);
      EXPECT_EQ(file->partial().completed_rows, 0u);
      EXPECT_EQ(file->partial().samples, o.samples);
      std::atomic<bool> later{false};
      RunOptions again = o;
      again.stop = &later;
      std::thread stopper([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(60));
        later = true;
      });
      second = run_study(s, again, file.get());
      stopper.join();
    }
    if (second.interrupted) {
      ASSERT_TRUE(std::filesystem::exists(cut + ".partial"));
      std::unique_ptr<ResultsFile> file = ResultsFile::resume(cut, 0.0);
      EXPECT_EQ(file->partial().completed_rows, second.completed);
      const RunResult last = run_study(s, o, file.get());
      EXPECT_FALSE(last.interrupted);
      // Resumed at the last whole reduction leaf (1024 rows; a nested design is its own leaf).
      const uint64_t leaf = std::string(name) == "nested" ? 1 : 1024;
      EXPECT_EQ(last.resumed_from, second.completed / leaf * leaf);
      expect_same_statistics(reference, last);
    } else {
      expect_same_statistics(reference, second);  // the machine outran the stopper
    }
    ASSERT_TRUE(std::filesystem::exists(cut));
    EXPECT_FALSE(std::filesystem::exists(cut + ".partial"));
    EXPECT_EQ(read_dataset<uint8_t>(full, "/status", H5T_NATIVE_UINT8),
              read_dataset<uint8_t>(cut, "/status", H5T_NATIVE_UINT8));
    // Every output column of the kernel is stored, also those without summary statistics (a
    // nested design's inner_failures_<mode>), and the resumed file holds the same rows.
    const auto kernel = make_kernel(s, o.samples, static_cast<uint64_t>(s.run.seed));
    for (const OutputColumn& c : kernel->outputs()) {
      const std::string p = "/outputs/" + c.name;
      for (const std::string& file : {full, cut}) {
        const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        const bool there = f >= 0 && H5Lexists(f, p.c_str(), H5P_DEFAULT) > 0;
        if (f >= 0) H5Fclose(f);
        ASSERT_TRUE(there) << file << ": no " << p;
      }
      const auto want = read_dataset<double>(full, p, H5T_NATIVE_DOUBLE);
      EXPECT_EQ(want.size(), o.samples) << name << " " << p;
      EXPECT_EQ(want, read_dataset<double>(cut, p, H5T_NATIVE_DOUBLE)) << name << " " << p;
    }
  }
}

TEST(Run, FileHasEveryDatasetWithUnits) {
  const std::string path = temp_path("layout.h5");
  std::filesystem::remove(path);
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml");
  RunOptions o;
  o.samples = 3000;
  const RunResult r = run_study_to_file(s, o, path, /*compress=*/true);
  for (const char* a : {"h2vtol_version", "format_version", "study_toml", "study_kind", "seed",
                        "sampler", "samples", "created_utc"}) {
    EXPECT_TRUE(has_string_attribute(path, "/", a)) << a;
  }
  for (const SampledField& sf : s.sampled) {
    EXPECT_EQ(read_dataset<double>(path, "/inputs/" + sf.path, H5T_NATIVE_DOUBLE).size(), 3000u);
    EXPECT_TRUE(has_string_attribute(path, "/inputs/" + sf.path, "units")) << sf.path;
  }
  for (const char* name : {"takeoff_mass_kg", "hydrogen_loaded_kg", "hydrogen_used_kg",
                           "hydrogen_margin_kg", "mission_energy_Wh", "hover_power_W",
                           "cruise_power_W", "battery_energy_used_Wh", "thrust_to_weight"}) {
    const auto v = read_dataset<double>(path, std::string("/outputs/") + name, H5T_NATIVE_DOUBLE);
    EXPECT_EQ(v.size(), 3000u) << name;
    for (double x : v) ASSERT_TRUE(std::isfinite(x)) << name;
    EXPECT_TRUE(has_string_attribute(path, std::string("/outputs/") + name, "units")) << name;
  }
  EXPECT_TRUE(has_string_attribute(path, "/status", "code_names"));
  EXPECT_TRUE(has_string_attribute(path, "/failure_modes", "bit_names"));
  const auto p = read_dataset<double>(path, "/summary/p_success", H5T_NATIVE_DOUBLE);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_DOUBLE_EQ(p[0], r.p_success());
  const auto ci = read_dataset<double>(path, "/summary/p_success_ci95", H5T_NATIVE_DOUBLE);
  ASSERT_EQ(ci.size(), 2u);
  EXPECT_LE(ci[0], p[0]);
  EXPECT_GE(ci[1], p[0]);
  EXPECT_EQ(read_dataset<double>(path, "/summary/outputs/takeoff_mass_kg/quantiles", H5T_NATIVE_DOUBLE).size(), 4u);
  EXPECT_TRUE(has_string_attribute(path, "/summary/outputs/takeoff_mass_kg/quantiles", "probabilities"));
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

TEST(Run, StudyTomlAttributeReparsesToTheSameStudy) {
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml",
                             {parse_override("payload.mass_kg=2.2")});
  const Study back = parse_study(study_to_toml(s), "roundtrip.toml");
  EXPECT_EQ(study_to_toml(back), study_to_toml(s));
  EXPECT_EQ(back.sampled.size(), s.sampled.size());
  EXPECT_EQ(s.sampled.size(), 7u);  // baseline samples 8 fields; --set fixed the payload
  EXPECT_DOUBLE_EQ(back.aircraft.mass.payload_kg, 2.2);
}

// ---- bad input: a clear error naming the field, nothing written ----------------------------
std::string error_of(const std::string& extra) {
  try {
    seed_study("kind = \"reliability\"\n", extra);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// ---- Issue 12: honest intervals, chunk-independent summaries, adaptive stopping -------------

// A nested study whose per-design probability is analytic (test::uniform_efficiency_p_success):
// design stage the hydrogen reserve r ~ U(0, 0.3), sized at the nominal stack efficiency 0.55;
// flight stage the efficiency ~ U(0.45, 0.60), nothing else.
Study analytic_nested_study() {
  return seed_study("kind = \"nested\"\nsampler = \"monte_carlo\"\nseed = 3",
                    "[mission]\nreserve_fraction = { dist = \"uniform\", min = 0.0, max = 0.3, "
                    "stage = \"design\" }\n[fuel_cell]\nefficiency = { dist = \"uniform\", "
                    "min = 0.45, max = 0.60, nominal = 0.55 }\n");
}

// Each design's analytic p from its stored row (the formula above).
std::vector<double> analytic_design_p(const Study& s, const std::string& file) {
  const std::vector<double> used = read_dataset<double>(file, "/outputs/hydrogen_used_kg", H5T_NATIVE_DOUBLE);
  const std::vector<double> loaded = read_dataset<double>(file, "/outputs/hydrogen_loaded_kg", H5T_NATIVE_DOUBLE);
  std::vector<double> p;
  for (size_t d = 0; d < used.size(); ++d) {
    p.push_back(test::uniform_efficiency_p_success(
        used[d], loaded[d] * s.aircraft.storage.usable_fraction,
        s.requirements.landing_reserve_fraction, 0.55, 0.45, 0.60));
  }
  return p;
}

TEST(Run, NestedDesignProbabilitiesMatchTheirAnalyticValues) {
  Study s = analytic_nested_study();
  s.run.inner_samples = 4000;
  RunOptions o;
  o.samples = 100;
  const std::string path = temp_path("analytic_nested.h5");
  std::remove(path.c_str());
  const RunResult r = run_study_to_file(s, o, path);
  const std::vector<double> exact = analytic_design_p(s, path);
  const std::vector<double> p = read_dataset<double>(path, "/outputs/p_success", H5T_NATIVE_DOUBLE);
  ASSERT_EQ(p.size(), exact.size());
  double mean_exact = 0.0;
  int interior = 0;
  for (size_t d = 0; d < p.size(); ++d) {
    // Binomial(4000, p_d) / 4000: within 4.5 standard deviations (each design 7e-6 to miss).
    const double sd = std::sqrt(exact[d] * (1.0 - exact[d]) / 4000.0);
    EXPECT_LE(std::abs(p[d] - exact[d]), 4.5 * sd + 1e-12) << "design " << d;
    mean_exact += exact[d] / static_cast<double>(p.size());
    if (exact[d] > 0.05 && exact[d] < 0.95) ++interior;
  }
  EXPECT_GE(interior, 30);  // the designs span the range of p, not only 0 and 1
  // The overall P(success) is the mean of the designs' p.
  EXPECT_NEAR(r.p_success(), mean_exact, 4.5 * 0.5 / std::sqrt(400000.0));
  std::remove(path.c_str());
}

// A nested design flies its inner flights with its own sized components: the stack rated, the
// battery and motors sized and the tank's volume as its outer sizing gave them. Each design's
// inner successes equal, flight for flight, a reliability study of that design (its design
// values fixed, sized once at the nominal values) flown from the design's inner seed: on
// studies/components.toml, which sizes the stack (continuous), the battery (mission), the motors
// (scaled) and a per-litre tank.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(Run, NestedInnerFlightsFlyTheDesignsSizedComponents) {
  std::ifstream in(std::string(H2VTOL_SOURCE_DIR) + "/studies/components.toml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string base = buffer.str();
  base = replaced(base, "\nefficiency = 0.5", "\nefficiency = { dist = \"truncated_normal\", mean = 0.5, "
                  "std = 0.03, min = 0.4, max = 0.6, nominal = 0.5 }");
  base = replaced(base, "mass_kg = 3.2", "mass_kg = { dist = \"normal\", mean = 3.3, std = 0.1, nominal = 3.2 }");
  const std::string header = "[study]\nname = \"components\"";
  const uint64_t seed = 5, inner = 400;
  const Study nested = parse_study(
      replaced(replaced(base, header, header + "\nkind = \"nested\"\nsampler = \"monte_carlo\"\n"
                                                "inner_samples = 400"),
               "reserve_fraction = 0.3",
               "reserve_fraction = { dist = \"uniform\", min = 0.05, max = 0.5, stage = \"design\" }"),
      "nested_components.toml");
  const std::unique_ptr<SampleKernel> kernel = make_kernel(nested, 6, seed);
  ASSERT_EQ(kernel->input_fields().size(), 1u);  // the design stage: the reserve
  std::vector<double> x(1), out(kernel->outputs().size());
  int interior = 0;
  for (uint64_t i = 0; i < 6; ++i) {
    const SampleOutcome o = kernel->evaluate(i, x.data(), out.data());
    ASSERT_TRUE(flown(o.status)) << i;
    char fixed[64];
    std::snprintf(fixed, sizeof fixed, "reserve_fraction = %.17g", x[0]);
    const Study design = parse_study(
        replaced(replaced(base, header, header + "\nkind = \"reliability\"\nsampler = \"monte_carlo\""),
                 "reserve_fraction = 0.3", fixed),
        "design_components.toml");
    const std::unique_ptr<SampleKernel> flights =
        make_kernel(design, inner, stream_key(seed, kStreamInner, i));
    const size_t k_in = flights->input_fields().size(), k_out = flights->outputs().size();
    std::vector<double> v(k_in * inner), w(k_out * inner);
    std::vector<uint8_t> status(inner);
    std::vector<uint32_t> bits(inner);
    flights->evaluate_block(0, inner, v.data(), w.data(), inner, status.data(), bits.data());
    uint64_t ok = 0;
    for (uint8_t st : status) ok += st == static_cast<uint8_t>(SampleStatus::success) ? 1 : 0;
    const double p = static_cast<double>(ok) / static_cast<double>(inner);
    EXPECT_EQ(out[kOutputCount], p) << "design " << i << " reserve " << x[0];
    if (p > 0.0 && p < 1.0) ++interior;
  }
  EXPECT_GE(interior, 2);  // the reserves span designs that sometimes fail
}

// The nested interval's coverage over repeated seeds (40 designs x 200 flights each) of the
// true P(success), the mean of the analytic p over designs (20 000 designs: standard error
// ~0.002, a twentieth of the small runs' half width): near 95 %. The pooled Wilson interval,
// which treats the 8000 grouped flights as independent, is several times too narrow and covers
// far less often.
TEST(Run, NestedIntervalCoversOverSeedsWherePooledWilsonDoesNot) {
  Study s = analytic_nested_study();
  s.run.inner_samples = 1;  // the designs' rows only
  RunOptions big;
  big.samples = 20000;
  big.has_seed = true;
  big.seed = 999;
  const std::string path = temp_path("analytic_truth.h5");
  std::remove(path.c_str());
  run_study_to_file(s, big, path);
  double truth = 0.0;
  const std::vector<double> exact = analytic_design_p(s, path);
  for (double p : exact) truth += p / static_cast<double>(exact.size());
  std::remove(path.c_str());
  s.run.inner_samples = 200;
  int covered = 0, pooled = 0;
  const int seeds = 60;
  for (int seed = 1; seed <= seeds; ++seed) {
    RunOptions o;
    o.samples = 40;
    o.has_seed = true;
    o.seed = static_cast<uint64_t>(seed);
    const RunResult r = run_study(s, o);
    EXPECT_EQ(r.p_success_ci95_method, IntervalMethod::student_t_over_designs);
    if (r.p_success_ci95.lo <= truth && truth <= r.p_success_ci95.hi) ++covered;
    if (r.wilson.lo <= truth && truth <= r.wilson.hi) ++pooled;
  }
  // Binomial(60, 0.95): 57 expected, sd 1.7; >= 52 is 3 sd below.
  EXPECT_GE(covered, 52) << "truth " << truth;
  EXPECT_LE(pooled, 40) << "truth " << truth;
  RecordProperty("covered", covered);
  RecordProperty("pooled_wilson_covered", pooled);
}

// A nested study counts failure modes over its inner flights: every failed inner flight has at
// least one mode, and the counts are the sums of the designs' inner_failures_<mode> columns.
TEST(Run, NestedFailureModesAreCountedOverInnerFlights) {
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/nested.toml",
                             {{"study.inner_samples", "100"}});
  RunOptions o;
  o.samples = 16;
  const RunResult r = run_study(s, o);
  ASSERT_LT(r.successes, r.trials);
  uint64_t modes = 0;
  for (uint64_t c : r.failure_counts) modes += c;
  EXPECT_GE(modes, r.trials - r.successes);
  for (int f = 0; f < kFailureBitCount; ++f) {
    const Interval ci = failure_share_interval(r, f);
    EXPECT_LE(ci.lo, failure_share(r, f));
    EXPECT_GE(ci.hi, failure_share(r, f));
  }
}

// Blocks are whole reduction leaves: the summary's floating-point merges follow the sample
// index, so the moments are bit-identical at any --chunk (and thread count).
TEST(Run, SummaryIsBitIdenticalAtAnyChunk) {
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml");
  RunOptions o;
  o.samples = 20000;
  o.chunk = 4096;
  const RunResult reference = run_study(s, o);
  for (uint64_t chunk : {1u, 1000u, 3000u, 8192u, 50000u}) {
    for (int threads : {1, 2}) {
      o.chunk = chunk;
      o.threads = threads;
      expect_same_statistics(reference, run_study(s, o));
    }
  }
}

// study.stop: checkpoints every `every` samples, fixed by the index; the stop point, the
// statistics and the convergence record are the same at 1 and 2 threads and at any chunk. The
// file holds exactly the samples of the run and its /convergence record.
TEST(Run, AdaptiveStopIsTheSameAtAnyThreadCountAndChunk) {
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml",
                             {{"study.samples", "400000"},
                              {"study.stop.p_success_half_width", "0.002"},
                              {"study.stop.every", "2048"}});
  RunOptions o;
  o.threads = 1;
  const RunResult one = run_study(s, o);
  ASSERT_TRUE(one.stop_met);
  EXPECT_LT(one.completed, 400000u);
  EXPECT_EQ(one.completed % 2048, 0u);
  EXPECT_LE(0.5 * (one.p_success_ci95.hi - one.p_success_ci95.lo), 0.002);
  // The previous checkpoint did not meet the target (the run stops at the first that does).
  ASSERT_GE(one.convergence.size(), 2u);
  const ConvergencePoint& before = one.convergence[one.convergence.size() - 2];
  EXPECT_GT(0.5 * (before.p_success_ci95.hi - before.p_success_ci95.lo), 0.002);
  EXPECT_EQ(one.convergence.back().samples, one.completed);
  const std::string path = temp_path("adaptive.h5");
  std::remove(path.c_str());
  for (uint64_t chunk : {1000u, 4096u, 65536u}) {
    o.threads = 2;
    o.chunk = chunk;
    const RunResult two = chunk == 65536u ? run_study_to_file(s, o, path) : run_study(s, o);
    EXPECT_EQ(two.completed, one.completed);
    EXPECT_TRUE(two.stop_met);
    expect_same_statistics(one, two);
    ASSERT_EQ(two.convergence.size(), one.convergence.size());
    for (size_t k = 0; k < one.convergence.size(); ++k) {
      EXPECT_EQ(two.convergence[k].samples, one.convergence[k].samples);
      EXPECT_EQ(two.convergence[k].p_success, one.convergence[k].p_success);
    }
  }
  EXPECT_EQ(read_dataset<uint8_t>(path, "/status", H5T_NATIVE_UINT8).size(), one.completed);
  const std::vector<uint64_t> cs = read_dataset<uint64_t>(path, "/convergence/samples", H5T_NATIVE_UINT64);
  EXPECT_EQ(cs.size(), one.convergence.size());
  EXPECT_EQ(cs.back(), one.completed);
  std::remove(path.c_str());
  // A target the maximum cannot meet: all samples run, and the run says how many it would need
  // (half width ~ 1 / sqrt(n): (achieved / target)^2 n).
  const Study hard = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml",
                                {{"study.samples", "8192"},
                                 {"study.stop.p_success_half_width", "0.0005"},
                                 {"study.stop.every", "4096"}});
  const RunResult r = run_study(hard, RunOptions{});
  EXPECT_FALSE(r.stop_met);
  EXPECT_EQ(r.completed, 8192u);
  const double half = 0.5 * (r.p_success_ci95.hi - r.p_success_ci95.lo);
  EXPECT_NEAR(static_cast<double>(r.stop_needed), std::pow(half / 0.0005, 2) * 8192.0, 1.0);
}

// [[expect.output]] gates a statistic by its interval: the 1 % quantile of the hydrogen margin.
TEST(Run, ExpectOutputGatesAQuantileByItsInterval) {
  const std::string extra =
      "\n[[expect.output]]\noutput = \"hydrogen_margin_kg\"\nstatistic = \"quantile\"\n"
      "probability = 0.01\nmin = ";
  const Study base = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml");
  RunOptions o;
  o.samples = 5000;
  const RunResult r = run_study(base, o);
  const int k = find_output(r, "hydrogen_margin_kg");
  ASSERT_GE(k, 0);
  const Interval ci = output_quantile_interval(r, k, 0.01);
  ASSERT_LT(ci.lo, ci.hi);
  for (const double limit : {ci.lo - 1e-6, ci.lo + 1e-6}) {
    std::string text = study_to_toml(base) + extra + exact_number_text(limit) + "\n";
    const Study s = parse_study(text, "expect.toml");
    ASSERT_EQ(s.expect.outputs.size(), 1u);
    std::string message;
    const bool ok = check_expectations(s, run_study(s, o), &message);
    EXPECT_EQ(ok, limit < ci.lo) << message;
    if (!ok) {
      EXPECT_NE(message.find("0.01 quantile of hydrogen_margin_kg"), std::string::npos) << message;
    }
  }
}

TEST(RunBadInput, UnknownDistribution) {
  const std::string e = error_of("[fuel_cell]\nefficiency = { dist = \"gaussian\", mean = 0.5 }\n");
  EXPECT_NE(e.find("fuel_cell.efficiency: unknown distribution \"gaussian\""), std::string::npos) << e;
}

TEST(RunBadInput, NegativeStandardDeviation) {
  const std::string e = error_of(
      "[fuel_cell]\nefficiency = { dist = \"truncated_normal\", mean = 0.5, std = -0.1, min = 0.4, max = 0.6 }\n");
  EXPECT_NE(e.find("fuel_cell.efficiency"), std::string::npos) << e;
  EXPECT_NE(e.find("std"), std::string::npos) << e;
}

TEST(RunBadInput, MinAboveMax) {
  const std::string e = error_of("[wing]\narea_m2 = { dist = \"uniform\", min = 1.0, max = 0.5 }\n");
  EXPECT_NE(e.find("wing.area_m2"), std::string::npos) << e;
  EXPECT_NE(e.find("min"), std::string::npos) << e;
}

TEST(RunBadInput, MissingParameterAndUnknownKey) {
  EXPECT_NE(error_of("[wing]\narea_m2 = { dist = \"uniform\", min = 0.5 }\n").find("needs 'max'"),
            std::string::npos);
  EXPECT_NE(error_of("[wing]\narea_m2 = { dist = \"uniform\", min = 0.5, max = 1, sd = 3 }\n")
                .find("sd: unknown key"),
            std::string::npos);
}

TEST(RunBadInput, DistributionOutsideTheFieldsRange) {
  const std::string e = error_of("[fuel_cell]\nefficiency = { dist = \"normal\", mean = 0.95, std = 0.1 }\n");
  EXPECT_NE(e.find("fuel_cell.efficiency"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the field's range [0.01, 1]"), std::string::npos) << e;
}

TEST(RunBadInput, CorrelationNotPositiveDefinite) {
  const std::string e = error_of(
      "[fuel_cell]\nefficiency = { dist = \"uniform\", min = 0.5, max = 0.6 }\n"
      "[rotor]\nfigure_of_merit = { dist = \"uniform\", min = 0.7, max = 0.8 }\n"
      "motor_efficiency = { dist = \"uniform\", min = 0.8, max = 0.9 }\n"
      "[[correlation]]\nfields = [\"fuel_cell.efficiency\", \"rotor.figure_of_merit\"]\nrank = 0.95\n"
      "[[correlation]]\nfields = [\"fuel_cell.efficiency\", \"rotor.motor_efficiency\"]\nrank = 0.95\n"
      "[[correlation]]\nfields = [\"rotor.figure_of_merit\", \"rotor.motor_efficiency\"]\nrank = -0.95\n");
  EXPECT_NE(e.find("not positive definite"), std::string::npos) << e;
  EXPECT_NE(e.find("fuel_cell.efficiency"), std::string::npos) << e;
  EXPECT_NE(e.find("rotor.motor_efficiency"), std::string::npos) << e;
}

TEST(RunBadInput, UnknownFieldPath) {
  EXPECT_NE(error_of("[fuel_cell]\nefficency = { dist = \"uniform\", min = 0.5, max = 0.6 }\n")
                .find("unknown field 'fuel_cell.efficency'"),
            std::string::npos);
  const std::string e = error_of(
      "[fuel_cell]\nefficiency = { dist = \"uniform\", min = 0.5, max = 0.6 }\n"
      "[[correlation]]\nfields = [\"fuel_cell.efficiency\", \"rotor.fig_of_merit\"]\nrank = 0.3\n");
  EXPECT_NE(e.find("rotor.fig_of_merit"), std::string::npos) << e;
}

TEST(RunBadInput, FieldsThatCannotVary) {
  EXPECT_NE(error_of("[rotor]\ncount = { dist = \"uniform\", min = 4, max = 6 }\n")
                .find("an integer field takes dist = \"choice\""),
            std::string::npos);
  EXPECT_NE(error_of("[rotor]\ncount = { dist = \"choice\", values = [4, 5.5] }\n").find("not an integer"),
            std::string::npos);
  EXPECT_NE(error_of("[sizing]\nmax_iterations = { dist = \"choice\", values = [4, 5] }\n")
                .find("cannot be given a distribution"),
            std::string::npos);
}

TEST(Run, IntegerAndChoiceFieldsTakeChoiceDistributions) {
  const Study s = seed_study(
      "kind = \"design_space\"\n",
      "[rotor]\ncount = { dist = \"choice\", values = [4, 5, 6], weights = [1, 2, 1] }\n"
      "[storage]\npreset = { dist = \"choice\", values = [\"compressed_350bar\", \"liquid\"] }\n");
  EXPECT_EQ(s.aircraft.rotor.count, 5);  // nominal: the most likely value
  const StudySampler sampler(s, {0, 1}, 1000, 3);
  int counts[7] = {0};
  int liquid = 0;
  for (uint64_t i = 0; i < 1000; ++i) {
    double v[2];
    sampler.draw(i, v);
    ModelParams p = s;
    ASSERT_TRUE(sampler.apply(v, p));
    ASSERT_GE(p.aircraft.rotor.count, 4);
    ASSERT_LE(p.aircraft.rotor.count, 6);
    ++counts[p.aircraft.rotor.count];
    if (p.aircraft.storage.preset == StoragePreset::liquid) {
      ++liquid;
      // GD was not given: it follows the sampled preset (seed 8.3.1: liquid 0.15).
      EXPECT_DOUBLE_EQ(p.aircraft.storage.gravimetric_density, 0.15);
    }
  }
  // weights 1:2:1 -> 250, 500, 250 of 1000 (binomial sd ~ 14-16; 5 sd)
  EXPECT_NEAR(counts[5], 500, 80);
  EXPECT_NEAR(counts[4], 250, 70);
  EXPECT_NEAR(liquid, 500, 80);
}

TEST(RunBadInput, SizingKindCannotRunAndNothingIsWritten) {
  const std::string path = temp_path("sizing_kind.h5");
  std::filesystem::remove(path);
  const Study s = load_study(kSeed);
  EXPECT_THROW(run_study_to_file(s, {}, path), InputError);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

}  // namespace
}  // namespace h2vtol

namespace h2vtol {
namespace {

TEST(Reliability, ANonFiniteModelResultIsAStatusNeverANumber) {
  // The safety net behind the fields' ranges: a value no study can set (a figure of merit of
  // 1e-307, below rotor.figure_of_merit's [0.01, 1]) makes the hover power infinite.
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml");
  const NominalDesign d = size_nominal(s);
  ModelParams p = d.params;
  p.aircraft.rotor.figure_of_merit = 1e-307;  // hover power ~ 600 W / 1e-307: inf
  const SampleResult r = fly_design(p, d);
  EXPECT_EQ(r.status, SampleStatus::model_not_finite);
  EXPECT_TRUE((r.failures & kFailNonFinite) != 0);
  for (double v : r.outputs) EXPECT_TRUE(std::isfinite(v)) << v;
  EXPECT_LT(r.limit_state, 0.0);
  EXPECT_EQ(status_name(static_cast<int>(SampleStatus::model_not_finite)), "model_not_finite");
}

}  // namespace
}  // namespace h2vtol
