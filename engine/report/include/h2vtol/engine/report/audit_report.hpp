#pragma once
// The seed audit (h2vtol audit) as a table or JSON rows.
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/audit.hpp"

namespace h2vtol {

std::string audit_text(const std::vector<AuditRow>& rows);
std::string audit_json(const std::vector<AuditRow>& rows);

}  // namespace h2vtol
