// Study files: the field table, defaults, the seed example, and bad input naming file:line:field.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>

#include "h2vtol/engine/evaluation/audit.hpp"
#include "h2vtol/engine/study/fields.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/engine/study/overrides.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

const std::string kSeedPath = std::string(H2VTOL_SOURCE_DIR) + "/studies/seed_example.toml";

// The message of the InputError that parsing `text` throws ("" if none is thrown).
std::string error_of(const std::string& text, const std::vector<Override>& overrides = {}) {
  try {
    parse_study(text, "bad.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FieldTable, PathsUniqueDefaultsInRangeChoicesKnown) {
  std::set<std::string_view> seen;
  for (const FieldSpec& f : study_fields()) {
    EXPECT_TRUE(seen.insert(f.path).second) << "duplicate " << f.path;
    EXPECT_FALSE(f.meaning.empty()) << f.path;
    if (f.type == FieldType::real || f.type == FieldType::integer) {
      EXPECT_TRUE(f.in_range(f.default_number)) << f.path << " default " << f.default_number;
    }
    if (f.type == FieldType::choice) {
      bool found = false;
      for (auto c : f.choices) found = found || c == f.default_text;
      EXPECT_TRUE(found) << f.path;
    }
  }
  EXPECT_GT(seen.size(), 50u);
}

// The effective-study echo writes the fields in table order, a [section] header where the
// section changes: each section's fields must be contiguous, or the echo repeats a header (TOML
// forbids redefining a table; a merge once split [transition] around [failure]).
TEST(FieldTable, EachSectionContiguous) {
  std::set<std::string_view> closed;
  std::string_view current;
  for (const FieldSpec& f : study_fields()) {
    const std::string_view section = f.path.substr(0, f.path.find('.'));
    if (section == current) continue;
    EXPECT_TRUE(closed.insert(current).second || current.empty()) << current;
    EXPECT_EQ(closed.count(section), 0u) << "section " << section << " split at " << f.path;
    current = section;
  }
}

TEST(FieldTable, DefaultStudyHoldsEveryDefault) {
  const Study s = default_study();
  for (const FieldSpec& f : study_fields()) {
    EXPECT_EQ(f.value_string(s), f.default_string()) << f.path;
  }
}

TEST(FieldTable, RangeTextShowsOpenAndClosedEnds) {
  EXPECT_EQ(find_field("fuel_cell.efficiency")->range_text(), "[0.01, 1]");
  EXPECT_EQ(find_field("storage.gravimetric_density")->range_text(), "[0.0001, 1)");
  EXPECT_EQ(find_field("payload.mass_kg")->range_text(), "[0, 10000]");
  EXPECT_EQ(find_field("nonexistent.field"), nullptr);
}

TEST(SeedExample, FileEqualsTheSeedStudyFieldByField) {
  const Study file = load_study(kSeedPath);
  const Study seed = seed_example_study();
  for (const FieldSpec& f : study_fields()) {
    if (f.type == FieldType::text) continue;  // name and description
    EXPECT_EQ(f.value_string(file), f.value_string(seed)) << f.path;
  }
  EXPECT_EQ(file.name, "seed_example");
  // The file writes its fields out: hover, ranges, reserve and the guess are all set there.
  for (const char* p : {"mission.takeoff_hover_s", "mission.reserve_fraction",
                        "sizing.initial_hydrogen_kg", "wing.cruise_lift_coefficient"}) {
    EXPECT_NE(std::find(file.fields_set.begin(), file.fields_set.end(), p), file.fields_set.end())
        << p;
  }
}

TEST(Loader, EmptyFileIsTheDefaultStudy) {
  const Study s = parse_study("", "empty.toml");
  const Study d = default_study();
  for (const FieldSpec& f : study_fields()) EXPECT_EQ(f.value_string(s), f.value_string(d));
}

TEST(Loader, IntegersAreAcceptedForRealFields) {
  const Study s = parse_study("[wing]\narea_m2 = 1\n", "x.toml");
  EXPECT_DOUBLE_EQ(s.aircraft.wing.area_m2, 1.0);
}

TEST(Loader, StoragePresetSetsTheDefaultGravimetricDensity) {
  const Study s = parse_study("[storage]\npreset = \"liquid\"\n", "x.toml");
  EXPECT_DOUBLE_EQ(s.aircraft.storage.gravimetric_density, 0.15);  // seed 8.3.1: 10-20 %
}

TEST(Loader, OverridesApplyAfterTheFile) {
  const Study s = parse_study("[wing]\narea_m2 = 1.0\n", "x.toml",
                              {parse_override("wing.area_m2=0.9"),
                               parse_override("storage.preset=\"compressed_700bar\"")});
  EXPECT_DOUBLE_EQ(s.aircraft.wing.area_m2, 0.9);
  EXPECT_EQ(s.aircraft.storage.preset, StoragePreset::compressed_700bar);
  EXPECT_DOUBLE_EQ(s.aircraft.storage.gravimetric_density, 0.05);
}

TEST(BadInput, UnknownKeyNamesFileLineAndSuggests) {
  const std::string e = error_of("[wing]\narea_m2 = 0.8\naera_m2 = 0.9\n");
  EXPECT_NE(e.find("bad.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown field 'wing.aera_m2'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'wing.area_m2'"), std::string::npos) << e;
}

TEST(BadInput, UnknownTableIsAnError) {
  const std::string e = error_of("[wingz]\narea_m2 = 0.8\n");
  EXPECT_NE(e.find("unknown field 'wingz'"), std::string::npos) << e;
}

TEST(BadInput, WrongTypeNamesFieldAndTypes) {
  const std::string e = error_of("\n[wing]\narea_m2 = \"big\"\n");
  EXPECT_NE(e.find("bad.toml:3: wing.area_m2: expected a number, got a string"),
            std::string::npos)
      << e;
  const std::string e2 = error_of("[rotor]\ncount = 5.5\n");
  EXPECT_NE(e2.find("rotor.count: expected an integer"), std::string::npos) << e2;
  const std::string e3 = error_of("[storage]\npreset = 3\n");
  EXPECT_NE(e3.find("storage.preset: expected a string"), std::string::npos) << e3;
  const std::string e4 = error_of("[wing]\narea_m2 = [1, 2]\n");
  EXPECT_NE(e4.find("got an array"), std::string::npos) << e4;
}

TEST(BadInput, NegativeMassNamesFieldAndRange) {
  const std::string e = error_of("[airframe]\nmass_kg = -1.0\n");
  EXPECT_NE(e.find("bad.toml:2: airframe.mass_kg = -1: must be in (0, 10000] kg"),
            std::string::npos)
      << e;
  const std::string e2 = error_of("[payload]\nmass_kg = -0.1\n");
  EXPECT_NE(e2.find("payload.mass_kg = -0.1: must be in [0, 10000] kg"), std::string::npos) << e2;
}

TEST(BadInput, EfficienciesOutsideZeroOne) {
  for (const char* text : {"[rotor]\nfigure_of_merit = 1.2\n", "[rotor]\nmotor_efficiency = 0\n",
                           "[fuel_cell]\nefficiency = -0.5\n",
                           "[rotor]\npropulsive_efficiency = 1.0001\n"}) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find("must be in [0.01, 1]"), std::string::npos) << text << " -> " << e;
  }
  // Exactly 1 is allowed: an ideal component.
  EXPECT_EQ(error_of("[rotor]\nfigure_of_merit = 1.0\n"), "");
}

TEST(BadInput, GravimetricDensityOutsideZeroOne) {
  for (const char* gd : {"0.0", "1.0", "1.5", "-0.1"}) {
    const std::string e =
        error_of(std::string("[storage]\npreset = \"custom\"\ngravimetric_density = ") + gd + "\n");
    EXPECT_NE(e.find("storage.gravimetric_density"), std::string::npos) << gd << " -> " << e;
    EXPECT_NE(e.find("[0.0001, 1)"), std::string::npos) << e;
  }
  // Inside (0, 1) but outside the preset's range: named with the preset and the hint.
  const std::string e = error_of("[storage]\ngravimetric_density = 0.08\n");
  EXPECT_NE(e.find("bad.toml:2: storage.gravimetric_density = 0.08: must be in [0.03, 0.05] for "
                   "storage.preset = compressed_350bar"),
            std::string::npos)
      << e;
  EXPECT_EQ(error_of("[storage]\npreset = \"custom\"\ngravimetric_density = 0.08\n"), "");
}

TEST(BadInput, ZeroRadius) {
  const std::string e = error_of("[rotor]\nradius_m = 0\n");
  EXPECT_NE(e.find("rotor.radius_m = 0: must be in [0.005, 10] m"), std::string::npos) << e;
}

TEST(BadInput, UnknownChoiceListsTheAllowedOnes) {
  const std::string e = error_of("[storage]\npreset = \"unobtainium\"\n");
  EXPECT_NE(e.find("storage.preset = \"unobtainium\": must be one of \"compressed_350bar\""),
            std::string::npos)
      << e;
}

TEST(BadInput, SyntaxErrorHasLine) {
  const std::string e = error_of("[wing]\narea_m2 = = 3\n");
  EXPECT_NE(e.find("bad.toml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
}

TEST(BadInput, PolarizationCoefficientsNeedTheCustomPreset) {
  const std::string e = error_of("[fuel_cell.polarization]\ntafel_V = 0.02\n");
  EXPECT_NE(e.find("bad.toml:2: fuel_cell.polarization.tafel_V"), std::string::npos) << e;
  EXPECT_NE(e.find("custom"), std::string::npos) << e;
  const Study s = parse_study(
      "[fuel_cell.polarization]\npreset = \"custom\"\ntafel_V = 0.02\n", "x.toml");
  EXPECT_DOUBLE_EQ(s.aircraft.fuel_cell.curve.tafel_V, 0.02);
}

TEST(BadInput, HorizonPresetOwnsItsCoefficients) {
  // The preset loads the Horizon H-series fit (tests/tools/fit_polarization.py) ...
  const Study s = parse_study(
      "[fuel_cell]\nmodel = \"polarization\"\n[fuel_cell.polarization]\n"
      "preset = \"horizon_h_series\"\n",
      "x.toml");
  EXPECT_EQ(s.polarization_preset, PolarizationPreset::horizon_h_series);
  const PolarizationCurve expected = horizon_h_series_curve();
  EXPECT_EQ(s.aircraft.fuel_cell.curve.open_circuit_V, expected.open_circuit_V);
  EXPECT_EQ(s.aircraft.fuel_cell.curve.tafel_V, expected.tafel_V);
  EXPECT_EQ(s.aircraft.fuel_cell.curve.resistance_ohm_cm2, expected.resistance_ohm_cm2);
  EXPECT_EQ(s.aircraft.fuel_cell.curve.mass_transport_V, expected.mass_transport_V);
  EXPECT_EQ(s.aircraft.fuel_cell.curve.mass_transport_cm2_A, expected.mass_transport_cm2_A);
  EXPECT_NE(s.aircraft.fuel_cell.curve.open_circuit_V, aerostak_200w_curve().open_circuit_V);
  // ... and the effective study writes the preset, not its coefficients.
  const std::string toml = study_to_toml(s);
  EXPECT_NE(toml.find("preset = \"horizon_h_series\""), std::string::npos) << toml;
  EXPECT_EQ(toml.find("tafel_V"), std::string::npos) << toml;
  // A coefficient given with it is an error naming the field, the preset and "custom".
  const std::string e = error_of(
      "[fuel_cell.polarization]\npreset = \"horizon_h_series\"\nresistance_ohm_cm2 = 0.3\n");
  EXPECT_NE(e.find("bad.toml:3: fuel_cell.polarization.resistance_ohm_cm2"), std::string::npos)
      << e;
  EXPECT_NE(e.find("preset = \"horizon_h_series\""), std::string::npos) << e;
  EXPECT_NE(e.find("custom"), std::string::npos) << e;
  const std::string o =
      error_of("", {parse_override("fuel_cell.polarization.preset=\"horizon_h_series\""),
                    parse_override("fuel_cell.polarization.tafel_V=0.02")});
  EXPECT_NE(o.find("fuel_cell.polarization.tafel_V"), std::string::npos) << o;
}

TEST(BadInput, CrossFieldErrorsCarryTheLineOfTheField) {
  // 40 cells x 1 cm^2 cannot deliver 2 kW: the models' validator names the field, the loader
  // adds where it was set.
  const std::string e = error_of(
      "[fuel_cell]\nmodel = \"polarization\"\ncell_area_cm2 = 1.0\nrated_power_W = 2000\n");
  EXPECT_NE(e.find("bad.toml:4: fuel_cell.rated_power_W = 2000: must not exceed"),
            std::string::npos)
      << e;
}

TEST(BadInput, OverridesAreCheckedLikeTheFile) {
  const std::string e = error_of("", {parse_override("wing.area_m2=-3")});
  EXPECT_NE(e.find("--set wing.area_m2=-3"), std::string::npos) << e;
  EXPECT_NE(e.find("must be in [0.01, 1000] m2"), std::string::npos) << e;
  const std::string e2 = error_of("", {parse_override("wing.area_m2=abc")});
  EXPECT_NE(e2.find("expected a number, got \"abc\""), std::string::npos) << e2;
  const std::string e3 = error_of("", {parse_override("wing.arae_m2=1")});
  EXPECT_NE(e3.find("unknown field 'wing.arae_m2'"), std::string::npos) << e3;
  EXPECT_THROW(parse_override("novalue"), InputError);
  EXPECT_THROW(parse_override("=3"), InputError);
}

TEST(BadInput, MissingFileIsAnInputError) {
  EXPECT_THROW(load_study("/nonexistent/study.toml"), InputError);
}

// Review finding (issue 9): TOML tables are visited in key order, so a sampled field of a table
// sorting before [study] ([airframe] here) took its default stage before study.kind was read:
// design_space.toml's stored study_toml said stage = "flight" for it.
TEST(StudyLoad, DefaultStageFollowsTheKindWhateverTheTableOrder) {
  const char* text = R"(
[airframe]
mass_kg = { dist = "uniform", min = 4.5, max = 5.5 }
[wing]
area_m2 = { dist = "uniform", min = 0.7, max = 0.9, stage = "flight" }
[study]
kind = "design_space"
)";
  const Study s = parse_study(text, "stage.toml");
  ASSERT_EQ(s.sampled.size(), 2u);
  EXPECT_EQ(s.sampled[0].path, "airframe.mass_kg");
  EXPECT_EQ(s.sampled[0].stage, Stage::design);  // the kind's default
  EXPECT_EQ(s.sampled[1].stage, Stage::flight);  // as given
  const std::string toml = study_to_toml(s);
  const size_t at = toml.find("mass_kg = { dist = \"uniform\"");
  ASSERT_NE(at, std::string::npos) << toml;
  const std::string line = toml.substr(at, toml.find('\n', at) - at);
  EXPECT_NE(line.find("stage = \"design\""), std::string::npos) << line;
  // The same through --set study.kind, which is applied after the file.
  const Study t = parse_study("[airframe]\nmass_kg = { dist = \"uniform\", min = 4.5, max = 5.5 }\n",
                              "stage.toml", {parse_override("study.kind=\"design_space\"")});
  EXPECT_EQ(t.sampled[0].stage, Stage::design);
  const Study r = parse_study("[airframe]\nmass_kg = { dist = \"uniform\", min = 4.5, max = 5.5 }\n"
                              "[study]\nkind = \"nested\"\n", "stage.toml");
  EXPECT_EQ(r.sampled[0].stage, Stage::flight);
}

// Issue 15, 7a: a sampled field's nominal value must be a value its distribution draws.
TEST(BadInput, NominalOutsideTheDistributionsSupport) {
  EXPECT_NE(error_of("[payload]\n\nmass_kg = { dist = \"uniform\", min = 1, max = 2, nominal = 3 }\n")
                .find("bad.toml:3: payload.mass_kg: nominal 3 lies outside the support [1, 2] of "
                      "its uniform distribution"),
            std::string::npos);
  EXPECT_NE(error_of("[payload]\nmass_kg = { dist = \"truncated_normal\", mean = 2, std = 0.1, "
                     "min = 1.8, max = 2.2, nominal = 2.5 }\n")
                .find("payload.mass_kg: nominal 2.5 lies outside the support [1.8, 2.2] of its "
                      "truncated_normal distribution"),
            std::string::npos);
  EXPECT_NE(error_of("[wind]\nspeed_m_s = { dist = \"weibull\", shape = 2, scale = 4, nominal = -1 }\n")
                .find("wind.speed_m_s: nominal -1 lies outside the support [0, inf) of its weibull "
                      "distribution"),
            std::string::npos);
  EXPECT_NE(error_of("[payload]\nmass_kg = { dist = \"triangular\", min = 1.8, mode = 2, max = 2.4, "
                     "nominal = 1.7 }\n")
                .find("nominal 1.7 lies outside the support [1.8, 2.4] of its triangular"),
            std::string::npos);
  EXPECT_NE(error_of("[payload]\nmass_kg = { dist = \"lognormal\", mu = 0.7, sigma = 0.1, nominal = 0 }\n")
                .find("nominal 0 lies outside the support (0, inf) of its lognormal"),
            std::string::npos);
  // Inside (a Weibull wind's 0 is its lower end): loads.
  EXPECT_EQ(error_of("[wind]\nspeed_m_s = { dist = \"weibull\", shape = 2, scale = 4, nominal = 0 }\n"), "");
  EXPECT_EQ(error_of("[payload]\nmass_kg = { dist = \"uniform\", min = 1, max = 2, nominal = 2 }\n"), "");
}

TEST(Studies, EveryStudyOfTheRepositoryLoads) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(H2VTOL_SOURCE_DIR) + "/studies")) {
    if (e.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(load_study(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GT(n, 5);
}

// Issue 15, 7b: nothing sampled is allowed but said.
TEST(Warnings, AStudyWithNothingSampledSaysEverySampleIsTheSameFlight) {
  const std::vector<std::string> w =
      study_warnings(parse_study("[study]\nkind = \"reliability\"\n", "flat.toml"));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("flat.toml: study.kind = \"reliability\" samples nothing"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("every sample is the same flight"), std::string::npos) << w[0];
  EXPECT_EQ(study_warnings(parse_study("[study]\nkind = \"transition\"\n", "t.toml")).size(), 1u);
  // Dryden turbulence is drawn per sample: a transition study's samples differ without fields.
  EXPECT_TRUE(study_warnings(parse_study("[study]\nkind = \"transition\"\n[transition]\n"
                                         "turbulence_wind_at_20ft_m_s = 5\n", "t.toml")).empty());
  EXPECT_TRUE(study_warnings(load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml")).empty());
  EXPECT_TRUE(study_warnings(default_study()).empty());  // a sizing study samples nothing anyway
}

// Issue 15, 7c: a transition study flies the five-rotor 6-DOF model: rotor.count is checked once,
// when the study is loaded (it was input_out_of_range in every sample).
TEST(BadInput, TransitionStudyNeedsFiveRotors) {
  const std::string rotors = "[rotor]\ncount = 4\nlayout = \"multirotor\"\n";
  const std::string sampled = "[payload]\nmass_kg = { dist = \"uniform\", min = 1.9, max = 2.1 }\n";
  const std::string message = "rotor.count = 4: the 6-DOF model has the seed's five rotors (rotor.count = 5)";
  EXPECT_NE(error_of(rotors + sampled + "[study]\nkind = \"transition\"\n").find("bad.toml:2: " + message),
            std::string::npos);
  EXPECT_NE(error_of(rotors + sampled + "[study]\nkind = \"sensitivity\"\n[sensitivity]\nbase = \"transition\"\n")
                .find("bad.toml:2: " + message),
            std::string::npos);
  EXPECT_NE(error_of(rotors + sampled + "[study]\nkind = \"transition\"\nestimator = \"subset\"\n").find(message),
            std::string::npos);
  EXPECT_NE(error_of(sampled + "[study]\nkind = \"transition\"\n",
                     {parse_override("rotor.layout=multirotor"), parse_override("rotor.count=6")})
                .find("rotor.count = 6: the 6-DOF model"),
            std::string::npos);
  EXPECT_EQ(error_of(rotors + sampled + "[study]\nkind = \"reliability\"\n"), "");  // no 6-DOF flight
}

// The keys a parser accepts, from its "unknown key (allowed: a, b, ...)" message.
std::vector<std::string> allowed_keys(const std::string& text) {
  const std::string message = error_of(text);
  const size_t at = message.find("(allowed: ");
  EXPECT_NE(at, std::string::npos) << text << "\n" << message;
  std::vector<std::string> keys;
  if (at == std::string::npos) return keys;
  const std::string list = message.substr(at + 10, message.find(')', at) - at - 10);
  size_t from = 0;
  while (from <= list.size()) {
    const size_t comma = std::min(list.find(", ", from), list.size());
    keys.push_back(list.substr(from, comma - from));
    from = comma + 2;
  }
  return keys;
}

// `h2vtol fields` lists the keys outside the field table (section_keys); each parser's allowed
// keys must be there, and each listed key must be one some parser allows.
TEST(SectionKeys, EqualTheKeysTheParsersAllow) {
  std::set<std::string> listed, allowed;
  for (const SectionKey& k : section_keys()) {
    EXPECT_TRUE(listed.insert(std::string(k.path)).second) << "duplicate " << k.path;
    EXPECT_FALSE(k.meaning.empty()) << k.path;
    EXPECT_FALSE(k.unit.empty() || k.range.empty() || k.default_text.empty()) << k.path;
  }
  auto add = [&](const std::string& prefix, const std::string& text,
                 std::set<std::string> tables = {}) {
    for (const std::string& key : allowed_keys(text)) {
      if (tables.count(key) || key.starts_with("[[")) continue;  // a sub-table, listed by its keys
      allowed.insert(prefix + key);
    }
  };
  add("expect.", "[expect]\nzz = 1\n");
  add("expect.output.", "[[expect.output]]\nzz = 1\n");
  add("correlation.", "[[correlation]]\nzz = 1\n");
  const std::string reliability = "[study]\nkind = \"reliability\"\n";
  add("optimize.", reliability + "[optimize]\nzz = 1\n", {"variables", "objective", "constraints"});
  const std::string variables = reliability +
      "[optimize]\n[[optimize.variables]]\npath = \"wing.area_m2\"\nmin = 0.5\nmax = 1.0\n";
  add("optimize.variables.", reliability + "[optimize]\n[[optimize.variables]]\nzz = 1\n");
  add("optimize.objective.", variables + "[optimize.objective]\nzz = 1\n");
  const std::string objective = variables + "[optimize.objective]\noutput = \"takeoff_mass_kg\"\n";
  for (const char* type : {"p_success", "quantile", "mean", "thrust_to_weight", "wing_loading",
                           "stall_speed", "disk_loading"}) {
    add("optimize.constraints.",
        objective + "[[optimize.constraints]]\ntype = \"" + type + "\"\nzz = 1\n");
  }
  for (const char* dist : {"fixed", "uniform", "normal", "truncated_normal", "lognormal",
                           "triangular", "beta", "weibull", "choice"}) {
    add("<field>.", std::string("[payload]\nmass_kg = { dist = \"") + dist + "\", zz = 1 }\n");
  }
  allowed.insert("<field>.dist");  // the key that picks the kind (skipped, not listed, by the loop)
  EXPECT_EQ(listed, allowed);
}

}  // namespace
}  // namespace h2vtol

// Issue 15 item 6: what --set does to a sampled field (engine/study/overrides.hpp).
namespace h2vtol {
namespace {

const std::string kBaselinePath = std::string(H2VTOL_SOURCE_DIR) + "/studies/baseline.toml";

const SampledField* sampled(const Study& s, const std::string& path) {
  for (const SampledField& sf : s.sampled) {
    if (sf.path == path) return &sf;
  }
  return nullptr;
}

TEST(SetSemantics, ANumberFixesTheFlownAndTheDesignValueAndSaysSo) {
  const Study file = load_study(kBaselinePath, {});
  ASSERT_NE(sampled(file, "wind.speed_m_s"), nullptr);  // the baseline's Weibull headwind
  const std::vector<Override> set{{"wind.speed_m_s", "8"}};
  const Study s = load_study(kBaselinePath, set);
  EXPECT_EQ(sampled(s, "wind.speed_m_s"), nullptr);
  EXPECT_EQ(s.mission.wind.speed_m_s, 8.0);
  const std::vector<std::string> notes = override_notes(file, set);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("fixed at 8 in every sample AND the nominal design is sized at it"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("--set wind.speed_m_s.nominal=8"), std::string::npos) << notes[0];
  // A field the file does not sample: nothing to say.
  EXPECT_TRUE(override_notes(file, {{"wing.area_m2", "0.9"}}).empty());
}

TEST(SetSemantics, ParameterNominalAndWholeDistribution) {
  const Study file = load_study(kBaselinePath, {});
  const SampledField* w0 = sampled(file, "wind.speed_m_s");
  ASSERT_NE(w0, nullptr);
  ASSERT_EQ(w0->distribution.kind, DistributionKind::weibull);

  // One parameter: the scale changes, the shape and the nominal stay.
  const Study a = load_study(kBaselinePath, {{"wind.speed_m_s.scale", "5"}});
  const SampledField* wa = sampled(a, "wind.speed_m_s");
  ASSERT_NE(wa, nullptr);
  EXPECT_EQ(wa->distribution.scale, 5.0);
  EXPECT_EQ(wa->distribution.shape, w0->distribution.shape);
  EXPECT_EQ(wa->nominal, w0->nominal);

  // The nominal only: the distribution stays, the design is sized at 8 m/s.
  const Study b = load_study(kBaselinePath, {{"wind.speed_m_s.nominal", "8"}});
  const SampledField* wb = sampled(b, "wind.speed_m_s");
  ASSERT_NE(wb, nullptr);
  EXPECT_EQ(wb->nominal, 8.0);
  EXPECT_EQ(wb->distribution.scale, w0->distribution.scale);
  EXPECT_EQ(b.mission.wind.speed_m_s, 8.0);  // the design value
  EXPECT_TRUE(override_notes(file, {{"wind.speed_m_s.nominal", "8"}}).empty());

  // A whole distribution, on a field the file fixes (the payload is triangular; the wing area fixed).
  const Study c = load_study(kBaselinePath, {{"wing.area_m2", "{dist = \"uniform\", min = 0.7, max = 0.9, nominal = 0.8}"}});
  const SampledField* wc = sampled(c, "wing.area_m2");
  ASSERT_NE(wc, nullptr);
  EXPECT_EQ(wc->distribution.kind, DistributionKind::uniform);
  EXPECT_EQ(wc->distribution.min, 0.7);
  EXPECT_EQ(wc->distribution.max, 0.9);
  // A parameter after the whole distribution edits that one.
  const Study d = load_study(kBaselinePath, {{"wing.area_m2", "{dist = \"uniform\", min = 0.7, max = 0.9, nominal = 0.8}"},
                                             {"wing.area_m2.max", "1.0"}});
  EXPECT_EQ(sampled(d, "wing.area_m2")->distribution.max, 1.0);
  // dist as a bare word.
  const Study e = load_study(kBaselinePath, {{"wind.speed_m_s.dist", "weibull"}});
  EXPECT_EQ(sampled(e, "wind.speed_m_s")->distribution.kind, DistributionKind::weibull);
}

TEST(SetSemantics, RefusalsNameTheSetAndTheProblem) {
  auto message = [](const std::vector<Override>& set) {
    try {
      load_study(kBaselinePath, set);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message({{"wind.speed_m_s.scal", "5"}}).find("unknown key"), std::string::npos);
  EXPECT_NE(message({{"wing.area_m2.min", "0.5"}}).find("has no distribution whose min could be set"), std::string::npos);
  EXPECT_NE(message({{"payload.mass_kg.min", "3"}}).find("must be min < max"), std::string::npos);
  EXPECT_NE(message({{"wind.speed_m_s", "{dist = \"weibull\", shape = 2"}}).find("not a TOML value"), std::string::npos);
  EXPECT_NE(message({{"wind.speed_m_s", "{dist = \"uniform\", min = 1, max = 2, nominal = 3}"}}).find("outside the support"),
            std::string::npos);
  for (const std::string& m : {message({{"wind.speed_m_s.scal", "5"}}), message({{"wing.area_m2.min", "0.5"}})}) {
    EXPECT_NE(m.find("--set"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace h2vtol
