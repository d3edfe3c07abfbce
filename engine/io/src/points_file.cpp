#include "h2vtol/engine/io/points_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "h2vtol/engine/io/h5file.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

std::string trim(std::string s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
  s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

PointColumns read_csv(const std::string& path, const std::vector<std::string>& fields) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the points file");
  PointColumns p;
  p.fields = fields;
  std::vector<int> column_of_field(fields.size(), -1);
  std::vector<std::vector<double>> columns(fields.size());
  std::string line;
  int line_number = 0;
  bool have_header = false;
  size_t cells_per_row = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    const std::vector<std::string> cells = split(line);
    const std::string at = path + ":" + std::to_string(line_number) + ": ";
    if (!have_header) {
      have_header = true;
      cells_per_row = cells.size();
      for (size_t c = 0; c < cells.size(); ++c) {
        const auto it = std::find(fields.begin(), fields.end(), cells[c]);
        if (it == fields.end()) {
          throw InputError(at + "column \"" + cells[c] + "\" is not a sampled field of the study; "
                           "the columns must be exactly its sampled fields: " + joined(fields));
        }
        const size_t k = static_cast<size_t>(it - fields.begin());
        if (column_of_field[k] >= 0) throw InputError(at + "column \"" + cells[c] + "\" appears twice");
        column_of_field[k] = static_cast<int>(c);
      }
      std::vector<std::string> missing;
      for (size_t k = 0; k < fields.size(); ++k) {
        if (column_of_field[k] < 0) missing.push_back(fields[k]);
      }
      if (!missing.empty()) {
        throw InputError(at + "the header lacks the sampled field" + (missing.size() > 1 ? "s " : " ") +
                         joined(missing) + " (the columns must be exactly: " + joined(fields) + ")");
      }
      continue;
    }
    if (cells.size() != cells_per_row) {
      throw InputError(at + std::to_string(cells.size()) + " values, the header has " +
                       std::to_string(cells_per_row));
    }
    for (size_t k = 0; k < fields.size(); ++k) {
      const std::string& cell = cells[static_cast<size_t>(column_of_field[k])];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(v)) {
        throw InputError(fields[k], at + fields[k] + " = \"" + cell + "\": not a finite number");
      }
      columns[k].push_back(v);
    }
  }
  if (!have_header) throw InputError(path + ": no header line (the sampled fields: " + joined(fields) + ")");
  p.points = fields.empty() ? 0 : columns[0].size();
  if (p.points == 0) throw InputError(path + ": no points after the header");
  p.values.reserve(fields.size() * p.points);
  for (const std::vector<double>& c : columns) p.values.insert(p.values.end(), c.begin(), c.end());
  return p;
}

PointColumns read_results_inputs(const std::string& path, const std::vector<std::string>& fields) {
  const StoredRun run = read_stored_run(path);
  if (!run.inputs_stored) {
    throw InputError(path + ": its inputs are not stored (run --no-inputs); `h2vtol inputs " + path +
                     "` draws them again into a file eval reads");
  }
  if (run.samples == 0) throw InputError(path + ": no rows");
  PointColumns p;
  p.fields = fields;
  p.points = run.samples;
  p.values.reserve(fields.size() * p.points);
  for (const std::string& f : fields) {
    const std::vector<double> column = read_f64_rows(path, "inputs/" + f, 0, run.samples);
    p.values.insert(p.values.end(), column.begin(), column.end());
  }
  return p;
}

}  // namespace

PointColumns read_points(const std::string& path, const std::vector<std::string>& fields) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such points file");
  if (fields.empty()) throw InputError(path + ": the study samples no field, so there is nothing to give per point");
  if (H5Fis_hdf5(path.c_str()) > 0) return read_results_inputs(path, fields);
  return read_csv(path, fields);
}

std::string points_csv(const PointColumns& p) {
  std::string out;
  for (size_t k = 0; k < p.fields.size(); ++k) out += (k ? "," : "") + p.fields[k];
  out += "\n";
  char buf[32];
  for (uint64_t j = 0; j < p.points; ++j) {
    for (size_t k = 0; k < p.fields.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%.17g", p.values[k * p.points + j]);
      out += (k ? "," : "") + std::string(buf);
    }
    out += "\n";
  }
  return out;
}

}  // namespace h2vtol
