#include "h2vtol/engine/report/audit_report.hpp"

#include <cmath>
#include <cstdio>

#include "h2vtol/engine/io/json.hpp"
#include "h2vtol/engine/report/format.hpp"

namespace h2vtol {

std::string audit_text(const std::vector<AuditRow>& rows) {
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%-36s %-16s %-5s %10s %12s %12s %9s %s\n", "quantity",
                "equation", "unit", "seed", "recomputed", "on printed", "rel diff", "flag");
  out += buf;
  int flagged = 0;
  for (const AuditRow& r : rows) {
    std::snprintf(buf, sizeof buf, "%-36s %-16s %-5s %10.4g %12.5g %12.5g %+8.1f%% %s\n",
                  r.quantity.c_str(), r.equation.c_str(), r.unit.c_str(), r.seed_value,
                  r.recomputed, r.from_printed, 100.0 * r.relative_difference,
                  r.flagged ? "DIFFERS" : "");
    out += buf;
    flagged += r.flagged ? 1 : 0;
  }
  std::snprintf(buf, sizeof buf,
                "\n%d of %zu printed values differ from the formulas by more than %.0f %%.\n"
                "'recomputed': from the seed's formulas with every upstream number recomputed; "
                "'on printed': the same formula on the seed's own printed inputs.\n",
                flagged, rows.size(), 100.0 * kAuditFlagThreshold);
  out += buf;
  out += "Notes:\n";
  for (const AuditRow& r : rows) {
    if (!r.note.empty()) out += "  " + r.quantity + " (" + r.equation + "): " + r.note + "\n";
  }
  return out;
}

std::string audit_json(const std::vector<AuditRow>& rows) {
  JsonWriter j;
  j.begin_object();
  j.field("flag_threshold", kAuditFlagThreshold);
  j.key("rows").begin_array();
  for (const AuditRow& r : rows) {
    j.begin_object();
    j.field("quantity", r.quantity);
    j.field("equation", r.equation);
    j.field("unit", r.unit);
    j.field("seed", r.seed_value);
    j.field("recomputed", r.recomputed);
    j.field("from_printed_inputs", r.from_printed);
    j.field("relative_difference", r.relative_difference);
    j.field("flagged", r.flagged);
    j.field("note", r.note);
    j.end_object();
  }
  j.end_array();
  j.end_object();
  return j.str();
}

}  // namespace h2vtol
