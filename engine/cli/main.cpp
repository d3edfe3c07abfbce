// h2vtol command line: size, fields, audit.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "h2vtol/engine/audit.hpp"
#include "h2vtol/engine/fields.hpp"
#include "h2vtol/engine/json.hpp"
#include "h2vtol/engine/report.hpp"
#include "h2vtol/engine/study.hpp"
#include "h2vtol/models/error.hpp"

namespace {

// Exit codes: 0 success; 1 unexpected failure; 2 bad input (study file, flag, field);
// 3 the sizing did not converge (status diverged, max_iterations or infeasible);
// 4 it converged but a design check failed (thrust-to-weight, stall, battery, fuel cell curve).
constexpr int kExitInternal = 1;
constexpr int kExitInput = 2;
constexpr int kExitNotConverged = 3;
constexpr int kExitCheckFailed = 4;

int run_size(const std::string& path, const std::vector<std::string>& sets, bool json) {
  std::vector<h2vtol::Override> overrides;
  for (const std::string& s : sets) overrides.push_back(h2vtol::parse_override(s));
  const h2vtol::Study study = h2vtol::load_study(path, overrides);
  const h2vtol::SizedDesign design = h2vtol::size_study(study);
  std::cout << (json ? h2vtol::sizing_report_json(design) + "\n"
                     : h2vtol::sizing_report_text(design));
  if (design.result.status != h2vtol::SizingStatus::converged) return kExitNotConverged;
  return design.checks.all_ok() ? 0 : kExitCheckFailed;
}

int run_fields(bool json) {
  if (json) {
    h2vtol::JsonWriter j;
    j.begin_array();
    for (const h2vtol::FieldSpec& f : h2vtol::study_fields()) {
      j.begin_object();
      j.field("path", f.path);
      j.field("unit", f.unit);
      j.field("range", f.range_text());
      j.field("default", f.default_string());
      j.field("meaning", f.meaning);
      j.end_object();
    }
    j.end_array();
    std::cout << j.str() << "\n";
    return 0;
  }
  std::printf("%-44s %-8s %-26s %-20s %s\n", "field", "unit", "range", "default", "meaning");
  for (const h2vtol::FieldSpec& f : h2vtol::study_fields()) {
    std::string range = f.range_text();
    std::printf("%-44s %-8s %-26s %-20s %s\n", std::string(f.path).c_str(),
                std::string(f.unit).c_str(), range.c_str(), f.default_string().c_str(),
                std::string(f.meaning).c_str());
  }
  return 0;
}

int run_audit(bool json) {
  const auto rows = h2vtol::seed_audit();
  std::cout << (json ? h2vtol::audit_json(rows) + "\n" : h2vtol::audit_text(rows));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"h2vtol: sizing and mission engine for hydrogen fuel cell VTOL UAVs"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(H2VTOL_VERSION));

  std::string study_path;
  std::vector<std::string> sets;
  bool json = false;

  CLI::App* size = app.add_subcommand("size", "size the aircraft of a study file and fly its mission");
  size->add_option("study", study_path, "study file (TOML)")->required();
  size->add_option("--set", sets, "override a field: --set path=value (repeatable)");
  size->add_flag("--json", json, "print one JSON object");

  CLI::App* fields = app.add_subcommand("fields", "print the table of study fields");
  fields->add_flag("--json", json, "print JSON");

  CLI::App* audit = app.add_subcommand("audit", "recompute the seed's section 13 numbers");
  audit->add_flag("--json", json, "print JSON rows");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitInput;
  }

  try {
    if (*size) return run_size(study_path, sets, json);
    if (*fields) return run_fields(json);
    if (*audit) return run_audit(json);
  } catch (const h2vtol::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitInput;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitInternal;
}
