#include "h2vtol/engine/io/export_file.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <memory>

#include "h2vtol/engine/evaluation/kernels.hpp"
#include "h2vtol/engine/io/h5file.hpp"
#include "h2vtol/engine/io/inputs_file.hpp"
#include "h2vtol/engine/io/output_path.hpp"
#include "h2vtol/engine/io/h5_reader.hpp"
#include "h2vtol/engine/io/results_file.hpp"
#include "h2vtol/engine/study/outputs.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

// Rows per pass (bounded memory).
constexpr uint64_t kRowsPerPass = uint64_t{1} << 16;

// What a results file's CSV is made of.
struct ExportPlan {
  StoredRun run;
  std::unique_ptr<H5Reader> file;
  std::unique_ptr<StoredInputs> drawn;  // --no-inputs: the inputs drawn again
  std::vector<std::string> inputs, outputs;  // the column names (datasets /inputs/<n>, /outputs/<n>)
  uint64_t rows = 0;
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> v;
  size_t at = 0;
  while (at <= text.size()) {
    const size_t comma = text.find(',', at);
    v.push_back(text.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return v;
}

ExportPlan plan_of(const std::string& path) {
  ExportPlan p;
  p.run = read_stored_run(path);  // InputError naming the file when not a results file
  p.file = std::make_unique<H5Reader>(path);
  uint64_t complete = 0;
  if (!p.file->uint64_attribute("/", "complete", &complete) || complete != 1 || !p.file->exists("/status")) {
    throw InputError(path + ": an incomplete run (root attribute complete = 0, or no /status): "
                     "finish it with `h2vtol run --resume` first");
  }
  const Study study = parse_study(p.run.study_toml, path + " (its study_toml)");
  const std::unique_ptr<SampleKernel> kernel = make_kernel(study, p.run.max_samples, p.run.seed);
  for (const H5Column& c : input_columns(study, kernel->input_fields())) p.inputs.push_back(c.name);
  std::string kept;
  if (p.file->string_attribute("/", "output_columns", &kept) && !kept.empty()) {
    p.outputs = split(kept);
  } else {
    for (const OutputColumn& o : kernel->outputs()) p.outputs.push_back(o.name);
  }
  p.rows = p.file->rows("/status");
  if (!p.run.inputs_stored && !p.inputs.empty() && p.rows > 0) {
    p.drawn = std::make_unique<StoredInputs>(path);
  }
  return p;
}

std::vector<std::string> all_columns(const ExportPlan& p) {
  std::vector<std::string> c{"index"};
  c.insert(c.end(), p.inputs.begin(), p.inputs.end());
  c.insert(c.end(), p.outputs.begin(), p.outputs.end());
  c.push_back("status");
  c.push_back("failure_modes");
  return c;
}

}  // namespace

std::vector<std::string> export_columns(const std::string& path) { return all_columns(plan_of(path)); }

uint64_t export_csv(const std::string& path, const std::vector<std::string>& columns,
                    std::ostream& out) {
  const ExportPlan p = plan_of(path);
  const std::vector<std::string> all = all_columns(p);
  // Each printed column: -1 index, -2 status, -3 failure_modes, else an index into the pass's
  // values (inputs, then outputs).
  std::vector<int> pick;
  const std::vector<std::string>& wanted = columns.empty() ? all : columns;
  const int d = static_cast<int>(p.inputs.size());
  for (const std::string& name : wanted) {
    int k = -4;
    if (name == "index") k = -1;
    if (name == "status") k = -2;
    if (name == "failure_modes") k = -3;
    for (int i = 0; i < d && k == -4; ++i) {
      if (p.inputs[static_cast<size_t>(i)] == name) k = i;
    }
    for (size_t i = 0; i < p.outputs.size() && k == -4; ++i) {
      if (p.outputs[i] == name) k = d + static_cast<int>(i);
    }
    if (k == -4) {
      std::string names;
      for (const std::string& c : all) names += (names.empty() ? "" : ", ") + c;
      throw InputError("--columns " + name + ": not a column of " + path + " (its columns: " + names + ")");
    }
    pick.push_back(k);
  }
  std::string line;
  for (size_t i = 0; i < wanted.size(); ++i) line += (i ? "," : "") + wanted[i];
  out << line << '\n';

  const size_t n_values = p.inputs.size() + p.outputs.size();
  std::vector<double> values, column;
  std::vector<uint8_t> status;
  std::vector<uint32_t> failures;
  std::vector<uint64_t> index;
  char buf[32];
  for (uint64_t at = 0; at < p.rows; at += kRowsPerPass) {
    const uint64_t n = std::min(kRowsPerPass, p.rows - at);
    values.assign(n_values * n, 0.0);
    if (p.drawn) {
      p.drawn->draw(at, n, values.data());
    } else if (p.run.inputs_stored) {
      for (size_t k = 0; k < p.inputs.size(); ++k) {
        p.file->f64_rows("/inputs/" + p.inputs[k], at, n, values.data() + k * n);
      }
    }
    for (size_t k = 0; k < p.outputs.size(); ++k) {
      p.file->f64_rows("/outputs/" + p.outputs[k], at, n, values.data() + (p.inputs.size() + k) * n);
    }
    status.resize(n);
    failures.resize(n);
    p.file->u8_rows("/status", at, n, status.data());
    p.file->u32_rows("/failure_modes", at, n, failures.data());
    index.resize(n);
    if (p.run.failures_only) {
      p.file->u64_rows("/index", at, n, index.data());
    } else {
      for (uint64_t j = 0; j < n; ++j) index[j] = p.run.first_row + at + j;
    }
    for (uint64_t j = 0; j < n; ++j) {
      line.clear();
      for (size_t i = 0; i < pick.size(); ++i) {
        if (i) line += ',';
        const int k = pick[i];
        if (k == -1) {
          line += std::to_string(index[j]);
        } else if (k == -2) {
          line += status_name(status[j]);
        } else if (k == -3) {
          bool first = true;
          for (int b = 0; b < kFailureBitCount; ++b) {
            if (failures[j] & (uint32_t{1} << b)) {
              if (!first) line += '|';
              line += failure_bit_name(b);
              first = false;
            }
          }
        } else {
          // %.17g (std::to_chars' general format at precision 17 is printf's), without printf.
          const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf,
                                                       values[static_cast<size_t>(k) * n + j],
                                                       std::chars_format::general, 17);
          line.append(buf, r.ptr);
        }
      }
      line += '\n';
      out << line;
    }
    if (!out) throw OutputError("the CSV could not be written (a closed pipe or a full disk)");
  }
  out.flush();
  if (!out) throw OutputError("the CSV could not be written (a closed pipe or a full disk)");
  return p.rows;
}

uint64_t export_csv_file(const std::string& path, const std::vector<std::string>& columns,
                         const std::string& out_path) {
  const OutputLock lock(out_path);
  const std::string temp = partial_path(out_path);
  std::remove(temp.c_str());  // a stale one (we hold the lock)
  uint64_t rows = 0;
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw output_error(out_path, "cannot create " + temp);
    try {
      rows = export_csv(path, columns, out);
    } catch (...) {
      out.close();
      std::remove(temp.c_str());
      throw;
    }
    out.close();
    if (!out) {
      std::remove(temp.c_str());
      throw output_error(out_path, "cannot write " + temp);
    }
  }
  durable_rename(temp, out_path);
  return rows;
}

}  // namespace h2vtol
