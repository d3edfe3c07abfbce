#pragma once
// What the h2vtol commands share: the exit codes (one table, printed by `h2vtol --help` and
// quoted by README.md, whose copy tests/cli/test_cli.cpp holds equal to --help's) and the
// parsing of flags CLI11 cannot check with a clear message (--seed, --progress).
#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "h2vtol/engine/exec/distribution.hpp"

namespace h2vtol::cli {

inline constexpr int kExitSuccess = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitInput = 2;
inline constexpr int kExitNotConverged = 3;
inline constexpr int kExitCheckFailed = 4;
inline constexpr int kExitExpectFailed = 5;
inline constexpr int kExitOutput = 6;
inline constexpr int kExitCheckMissed = 7;
inline constexpr int kExitRankLost = kRankLostExitCode;  // engine/exec/distribution.hpp
inline constexpr int kExitSigint = 130;
inline constexpr int kExitSigterm = 143;

struct ExitCodeDoc {
  const char* code;     // "130 / 143" for the signal pair
  const char* meaning;  // one line
};
// Every exit code of h2vtol, in order.
std::span<const ExitCodeDoc> exit_codes();
// The "Exit codes:" block of --help: a title line, then one "  CODE  meaning" line per code.
std::string exit_codes_text();

// --seed S: an unsigned 64-bit integer in decimal, 0 to 18446744073709551615 (what the results
// file stores). Throws InputError naming the flag and the range for anything else.
uint64_t parse_seed(const std::string& flag, const std::string& text);
// Adds `--seed` to `app` as text (CLI11's own conversion message names no range).
CLI::Option* add_seed_option(CLI::App* app, std::string& seed_text, const std::string& help);

// --progress auto|always|never: auto shows it only when stderr is a terminal.
enum class ProgressChoice { automatic, always, never };
CLI::Option* add_progress_option(CLI::App* app, ProgressChoice& choice);
// Whether progress is shown, and whether as a live terminal line (else a line per 10 % / 30 s).
struct ProgressDisplay {
  bool shown = false;
  bool terminal = false;
};
ProgressDisplay progress_display(ProgressChoice choice);

}  // namespace h2vtol::cli
