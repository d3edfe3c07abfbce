// h2vtol analyze-run: the sensitivity analysis and failure attribution of a results file, run as
// a user runs it on studies/baseline.toml, checked against what the baseline's physics says.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "h2vtol/engine/io/run_analysis_file.hpp"
#include "h2vtol/engine/report/run_analysis.hpp"

namespace {

using h2vtol::test::CliRun;
using h2vtol::test::has;
using h2vtol::test::run_cli;

const std::string kBaseline = std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml";

// A fresh folder of this test's files.
std::string test_dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "h2vtol_analyze_" + name + "/";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The baseline run at 20 000 samples into `path` (with `extra` flags).
void run_baseline(const std::string& path, const std::string& extra = "") {
  const CliRun r = run_cli("run " + kBaseline + " --samples 20000 --out " + path + " " + extra);
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

// The analysis file read back with the HDF5 C API alone.
class AnalysisFile {
 public:
  explicit AnalysisFile(const std::string& path)
      : id_(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~AnalysisFile() {
    if (id_ >= 0) H5Fclose(id_);
  }
  bool ok() const { return id_ >= 0; }
  hid_t id() const { return id_; }
  std::vector<double> f64(const std::string& path) const { return read<double>(path, H5T_NATIVE_DOUBLE); }
  std::vector<int> i32(const std::string& path) const { return read<int>(path, H5T_NATIVE_INT); }
  // The string array attribute `inputs` of /analysis.
  std::vector<std::string> inputs() const {
    std::vector<std::string> names;
    const hid_t a = H5Aopen_by_name(id_, "/analysis", "inputs", H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0) return names;
    const hid_t space = H5Aget_space(a);
    std::vector<char*> text(static_cast<size_t>(H5Sget_simple_extent_npoints(space)));
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);  // as h2vtol writes its strings
    if (H5Aread(a, type, text.data()) >= 0) {
      for (char* t : text) {
        names.emplace_back(t);
        H5free_memory(t);
      }
    }
    H5Tclose(type);
    H5Sclose(space);
    H5Aclose(a);
    return names;
  }
  // Every dataset's raw bytes, by path (the bit-for-bit comparison of two analyses).
  std::map<std::string, std::string> datasets() const {
    std::map<std::string, std::string> out;
    H5Ovisit2(id_, H5_INDEX_NAME, H5_ITER_INC, &visit, &out, H5O_INFO_BASIC);
    return out;
  }

 private:
  template <class T>
  std::vector<T> read(const std::string& path, hid_t type) const {
    std::vector<T> v;
    const hid_t d = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
    if (d < 0) return v;
    const hid_t space = H5Dget_space(d);
    v.resize(static_cast<size_t>(H5Sget_simple_extent_npoints(space)));
    if (H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) v.clear();
    H5Sclose(space);
    H5Dclose(d);
    return v;
  }
  static herr_t visit(hid_t object, const char* name, const H5O_info_t* info, void* data) {
    if (info->type != H5O_TYPE_DATASET) return 0;
    const hid_t d = H5Dopen2(object, name, H5P_DEFAULT);
    const hid_t type = H5Dget_type(d);
    const hid_t space = H5Dget_space(d);
    std::string bytes(static_cast<size_t>(H5Sget_simple_extent_npoints(space)) * H5Tget_size(type), '\0');
    H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
    (*static_cast<std::map<std::string, std::string>*>(data))[name] = bytes;
    H5Sclose(space);
    H5Tclose(type);
    H5Dclose(d);
    return 0;
  }
  hid_t id_;
};

size_t index_of(const std::vector<std::string>& names, const std::string& name) {
  return static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

TEST(CliAnalyzeRun, BaselineFailuresAndMarginsFollowThePhysics) {
  const std::string dir = test_dir("physics");
  run_baseline(dir + "b.h5");
  const CliRun json = run_cli("analyze-run " + dir + "b.h5 --json > " + dir + "b.json");
  ASSERT_EQ(json.exit_code, 0) << json.output;
  std::ifstream in(dir + "b.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // One JSON object on one line, with its documented keys, parsed by Python's json module.
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.front(), '{');
  EXPECT_EQ(text.find('\n'), text.size() - 1);
  for (const char* key : {"source", "analysis_file", "format_version", "samples", "flown", "inputs",
                          "outputs", "skipped", "failure_attribution", "first_order_ci95",
                          "spearman_ci95", "src", "r_squared", "standardised_difference_ci95",
                          "p_fail_ci95", "failure_modes", "separating"}) {
    EXPECT_TRUE(has(text, std::string("\"") + key + "\":")) << key;
  }
  EXPECT_FALSE(has(text, "null"));
  EXPECT_FALSE(has(text, "nan"));
  EXPECT_EQ(std::system(("/usr/bin/python3 -c 'import json, sys; json.load(open(sys.argv[1]))' " +
                         dir + "b.json").c_str()),
            0);

  // The default analysis file, next to the results file.
  const AnalysisFile f(dir + "b.analysis.h5");
  ASSERT_TRUE(f.ok());
  const std::vector<std::string> inputs = f.inputs();
  ASSERT_EQ(inputs.size(), 8u);  // the baseline's sampled fields
  const size_t wind = index_of(inputs, "wind.speed_m_s");
  const size_t airframe = index_of(inputs, "airframe.mass_kg");
  const size_t payload = index_of(inputs, "payload.mass_kg");
  const size_t efficiency = index_of(inputs, "fuel_cell.efficiency");
  const size_t drag = index_of(inputs, "wing.zero_lift_drag_coefficient");
  const size_t merit = index_of(inputs, "rotor.figure_of_merit");
  ASSERT_LT(std::max({wind, airframe, payload, efficiency, drag, merit}), inputs.size());

  // Failures: every baseline failure is a hydrogen failure, and what sends a sample there is the
  // headwind: the leg out at V - w and back at V + w takes (L/(V - w) + L/(V + w)) =
  // (2 L / V) / (1 - (w/V)^2), which grows without bound as w nears V = 20 m/s, while the
  // technology scatter (efficiency 3.6 %, drag 8 %) moves the hydrogen needed by a few percent.
  // The failed samples' wind is far above the successful ones' (2.9 sd at this seed).
  const std::string fa = "/analysis/failure_attribution/";
  const std::vector<int> fa_rank = f.i32(fa + "ranking");
  ASSERT_EQ(fa_rank.size(), inputs.size());
  EXPECT_EQ(inputs[static_cast<size_t>(fa_rank[0])], "wind.speed_m_s");
  const std::vector<double> diff = f.f64(fa + "standardised_difference");
  const std::vector<double> diff_ci = f.f64(fa + "standardised_difference_ci95");
  EXPECT_GT(diff[wind], 2.0);
  EXPECT_GT(diff_ci[2 * wind], 1.5);       // lo
  EXPECT_LT(diff[efficiency], 0.0);        // a less efficient stack fails more often
  EXPECT_GT(diff[drag], 0.0);              // so does a draggier wing
  EXPECT_GT(f.f64(fa + "failures")[0], 10.0);
  const std::vector<double> means_f = f.f64(fa + "failed_mean"), means_s = f.f64(fa + "successful_mean");
  EXPECT_GT(means_f[wind], means_s[wind] + 3.0);  // m/s

  // The limit state over every sample: the headwind is the largest driver of failures but not of
  // the limit state's whole variance: over the bulk of the Weibull (mean 3.5 m/s) the trip time
  // grows as (w/V)^2, a few percent, as much as the efficiency's 1/eta (3.6 % scatter) and the
  // drag's (8 % on the cruise power). So at this seed the efficiency has the larger first-order
  // index (0.32 against 0.26 for the wind and 0.23 for the drag); the wind is one of the three
  // leading inputs, which explain most of the variance, with the expected signs.
  const std::string ls = "/analysis/limit_state/";
  const std::vector<double> s_ls = f.f64(ls + "first_order");
  const std::vector<int> ls_rank = f.i32(ls + "ranking");
  ASSERT_EQ(ls_rank.size(), inputs.size());
  std::vector<std::string> leading;
  for (size_t r = 0; r < 3; ++r) leading.push_back(inputs[static_cast<size_t>(ls_rank[r])]);
  EXPECT_NE(std::find(leading.begin(), leading.end(), "wind.speed_m_s"), leading.end());
  EXPECT_NE(std::find(leading.begin(), leading.end(), "fuel_cell.efficiency"), leading.end());
  EXPECT_NE(std::find(leading.begin(), leading.end(), "wing.zero_lift_drag_coefficient"), leading.end());
  EXPECT_GT(s_ls[wind], 0.15);
  EXPECT_GT(f.f64(ls + "first_order_ci95")[2 * wind], 0.1);
  EXPECT_GT(s_ls[wind] + s_ls[efficiency] + s_ls[drag], 0.7);
  EXPECT_GT(f.f64(ls + "r_squared")[0], 0.7);
  const std::vector<double> rho_ls = f.f64(ls + "spearman");
  EXPECT_LT(rho_ls[wind], 0.0);
  EXPECT_GT(rho_ls[efficiency], 0.0);
  EXPECT_LT(rho_ls[drag], 0.0);

  // Every index of every output within [-0.05, 1.05] (bias-corrected, not clipped: a little
  // below 0 for an input without effect), every Spearman and interval end within [-1, 1].
  std::map<std::string, std::string> all = f.datasets();
  int outputs = 0;
  for (const auto& [path, bytes] : all) {
    const bool first_order = path.size() > 12 && path.rfind("/first_order") == path.size() - 12;
    const bool first_order_ci = path.find("/first_order_ci95") != std::string::npos;
    const bool spearman = path.find("/spearman") != std::string::npos;
    if (!first_order && !first_order_ci && !spearman) continue;
    outputs += first_order ? 1 : 0;
    for (double v : f.f64("/" + path)) {
      EXPECT_TRUE(std::isfinite(v)) << path;
      if (first_order || first_order_ci) {
        EXPECT_GE(v, -0.05) << path;
        EXPECT_LE(v, 1.05) << path;
      } else {
        EXPECT_GE(v, -1.0) << path;
        EXPECT_LE(v, 1.0) << path;
      }
    }
  }
  EXPECT_GE(outputs, 10);

  // Spearman signs the physics gives, each interval clear of 0: more airframe or payload mass
  // needs more hydrogen (less margin) and more hover power and gives less thrust-to-weight; a
  // better stack or rotor needs less; more drag, more cruise power.
  auto rho_ci = [&](const std::string& output, size_t input) {
    const std::vector<double> ci = f.f64("/analysis/" + output + "/spearman_ci95");
    return std::pair<double, double>(ci.at(2 * input), ci.at(2 * input + 1));
  };
  EXPECT_LT(rho_ci("hydrogen_margin_kg", airframe).second, 0.0);
  EXPECT_LT(rho_ci("hydrogen_margin_kg", payload).second, 0.0);
  EXPECT_LT(rho_ci("hydrogen_margin_kg", wind).second, 0.0);
  EXPECT_GT(rho_ci("hydrogen_margin_kg", efficiency).first, 0.0);
  EXPECT_GT(rho_ci("hover_power_W", airframe).first, 0.0);
  EXPECT_LT(rho_ci("hover_power_W", merit).second, 0.0);
  EXPECT_GT(rho_ci("cruise_power_W", drag).first, 0.0);
  EXPECT_LT(rho_ci("thrust_to_weight", airframe).second, 0.0);
  // The cruise power does not depend on the figure of merit (a hover quantity).
  const std::pair<double, double> none = rho_ci("cruise_power_W", merit);
  EXPECT_LT(std::abs(none.first + none.second) / 2.0, 0.05);

  // The text report: the constant columns noted, the wind named in words, the file named.
  const CliRun report = run_cli("analyze-run " + dir + "b.h5 --out " + dir + "text.h5 --output limit_state");
  ASSERT_EQ(report.exit_code, 0) << report.output;
  EXPECT_TRUE(has(report.output, "the failed samples had a wind.speed_m_s")) << report.output;
  EXPECT_TRUE(has(report.output, "sd above the successful ones'")) << report.output;
  EXPECT_TRUE(has(report.output, "limit_state over all 20000 samples")) << report.output;
  EXPECT_TRUE(has(report.output, "wrote " + dir + "text.h5")) << report.output;
  const CliRun constant = run_cli("analyze-run " + dir + "b.h5 --out " + dir + "constant.h5 "
                                  "--output hydrogen_loaded_kg");
  ASSERT_EQ(constant.exit_code, 0) << constant.output;
  EXPECT_TRUE(has(constant.output, "hydrogen_loaded_kg: constant over the 20000 flown samples"))
      << constant.output;
}

TEST(CliAnalyzeRun, NoInputsFileGivesTheSameAnalysisBitForBit) {
  const std::string dir = test_dir("no_inputs");
  run_baseline(dir + "stored.h5");
  run_baseline(dir + "drawn.h5", "--no-inputs");
  const CliRun a = run_cli("analyze-run " + dir + "stored.h5");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const CliRun b = run_cli("analyze-run " + dir + "drawn.h5");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_TRUE(has(b.output, "drawn again from the stored study and seed")) << b.output;
  const std::map<std::string, std::string> da = AnalysisFile(dir + "stored.analysis.h5").datasets();
  const std::map<std::string, std::string> db = AnalysisFile(dir + "drawn.analysis.h5").datasets();
  EXPECT_GT(da.size(), 100u);
  ASSERT_EQ(da.size(), db.size());
  for (const auto& [path, bytes] : da) {
    ASSERT_TRUE(db.count(path)) << path;
    EXPECT_TRUE(db.at(path) == bytes) << path << " differs";
  }
}

TEST(CliAnalyzeRun, RefusesWhatIsNotAFinishedResultsFileNamingIt) {
  const std::string dir = test_dir("refusals");
  auto refused = [](const std::string& args, const std::string& message) {
    const CliRun r = run_cli("analyze-run " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_TRUE(has(r.output, message)) << args << "\n" << r.output;
  };
  refused(dir + "missing.h5", dir + "missing.h5: no such file");
  std::ofstream(dir + "text.h5") << "not HDF5\n";
  refused(dir + "text.h5", dir + "text.h5: not an HDF5 file");
  // An optimize file (what `h2vtol optimize` writes at its root: command = "optimize").
  {
    const hid_t file = H5Fcreate((dir + "optimize.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);  // as h2vtol writes its strings
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate2(file, "command", type, space, H5P_DEFAULT, H5P_DEFAULT);
    const char* value = "optimize";
    H5Awrite(attr, type, &value);
    H5Aclose(attr);
    H5Sclose(space);
    H5Tclose(type);
    H5Fclose(file);
  }
  refused(dir + "optimize.h5", dir + "optimize.h5: a file of `h2vtol optimize`");
  run_baseline(dir + "b.h5");
  // A truncated copy, and an unfinished run's temporary.
  {
    std::ifstream src(dir + "b.h5", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(src)), std::istreambuf_iterator<char>());
    std::ofstream(dir + "truncated.h5", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
    std::ofstream(dir + "b.h5.partial", std::ios::binary) << bytes;
  }
  refused(dir + "truncated.h5", dir + "truncated.h5: ");
  refused(dir + "b.h5.partial", dir + "b.h5.partial: the temporary of an unfinished run");
  refused(dir + "b.h5 --output no_such_output", "b.h5 has no output no_such_output");
  // An existing analysis file is kept without --force, replaced with it.
  std::ofstream(dir + "taken.h5") << "keep\n";
  refused(dir + "b.h5 --out " + dir + "taken.h5 --output limit_state", dir + "taken.h5: exists; use --force");
  std::ifstream kept(dir + "taken.h5");
  std::string line;
  std::getline(kept, line);
  EXPECT_EQ(line, "keep");
  refused(dir + "b.h5 --out " + dir + "b.h5 --force", "is the results file analysed");
  const CliRun forced = run_cli("analyze-run " + dir + "b.h5 --out " + dir + "taken.h5 --output limit_state --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_TRUE(AnalysisFile(dir + "taken.h5").ok());
  EXPECT_FALSE(std::filesystem::exists(dir + "taken.h5.partial"));
}

// A separating input (one value over the failed samples, another over the successful ones: the
// pooled sd is 0 and the standardised difference infinite) is stored as the largest finite
// double with its sign, its interval likewise, and flagged; the text says so in words. Built
// in memory (no run separates its failures so cleanly) and written by the command's writer.
TEST(CliAnalyzeRun, SeparatingInputIsStoredFiniteAndFlagged) {
  const std::string dir = test_dir("separating");
  h2vtol::RunColumns c;
  c.path = dir + "synthetic.h5";
  c.run.samples = 8;
  c.run.study_kind = "reliability";
  c.run.seed = 1;
  c.input_names = {"a.separating", "b.noise"};
  c.input_units = {"m", "kg"};
  const std::vector<uint8_t> status = {0, 1, 0, 1, 0, 1, 0, 1};
  c.status = status;
  c.inputs.resize(16);
  for (size_t j = 0; j < 8; ++j) {
    c.inputs[j] = status[j] ? 2.0 : 1.0;                       // separating: failed at 2, else 1
    c.inputs[8 + j] = 0.1 * static_cast<double>((j * 5) % 8);  // no pattern in the status
  }
  c.output_names = {"limit_state"};
  c.output_units = {"-"};
  c.outputs = {{}};
  for (size_t j = 0; j < 8; ++j) c.outputs[0].push_back((status[j] ? -0.1 : 0.1) + 0.01 * c.inputs[8 + j]);
  c.failure_modes = {0, 1, 0, 1, 0, 1, 0, 1};
  c.failure_bit_names = {"hydrogen"};
  const h2vtol::RunAnalysis a = h2vtol::analyze_run(c, {});
  ASSERT_TRUE(a.failure.separating[0]);
  EXPECT_TRUE(std::isinf(a.failure.standardised_difference[0]));
  const std::string out = dir + "synthetic.analysis.h5";
  h2vtol::write_run_analysis_file(a, out);
  const AnalysisFile f(out);
  ASSERT_TRUE(f.ok());
  const std::string fa = "/analysis/failure_attribution/";
  const double max = std::numeric_limits<double>::max();
  EXPECT_EQ(f.f64(fa + "standardised_difference")[0], max);
  const std::vector<double> ci = f.f64(fa + "standardised_difference_ci95");
  EXPECT_EQ(ci[0], max);
  EXPECT_EQ(ci[1], max);
  const std::vector<int> separating = f.i32(fa + "separating");
  EXPECT_EQ(separating, (std::vector<int>{1, 0}));
  EXPECT_EQ(f.i32(fa + "ranking")[0], 0);  // ranked first
  EXPECT_EQ(f.f64(fa + "p_fail")[0], 0.5);
  for (const auto& [path, bytes] : f.datasets()) {
    for (double v : f.f64("/" + path)) EXPECT_TRUE(std::isfinite(v)) << path;
  }
  const std::string text = h2vtol::run_analysis_text(a, out);
  EXPECT_TRUE(has(text, "a.separating separates the failed samples (all 2 m) from the successful ones (all 1 m)"))
      << text;
  EXPECT_TRUE(has(h2vtol::run_analysis_json(a, out), "\"separating\":true"));
}

}  // namespace
