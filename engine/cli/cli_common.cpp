#include "cli_common.hpp"

#include <unistd.h>

#include <array>
#include <charconv>
#include <cstdio>
#include <map>

#include "h2vtol/models/error.hpp"

namespace h2vtol::cli {
namespace {

// README.md, "Exit codes", is this list as `h2vtol --help` prints it (Cli.ReadmeExitCodesAreHelps).
constexpr std::array kExitCodes{
    ExitCodeDoc{"0", "success"},
    ExitCodeDoc{"1", "an internal error"},
    ExitCodeDoc{"2", "bad input: study file, flag or field (the message names the file, line, "
                     "field, value and allowed range)"},
    ExitCodeDoc{"3", "the sizing did not converge (diverged, max_iterations, infeasible; the "
                     "report is still printed); analyze: the mission cannot be flown; optimize: "
                     "no feasible design; a rare-event estimator gave no finite estimate"},
    ExitCodeDoc{"4", "it converged but a design check failed (the criteria of "
                     "engine/evaluation/criteria.hpp); trim, simulate: no trim, a limit broken"},
    ExitCodeDoc{"5", "run: an [expect] of the study did not hold"},
    ExitCodeDoc{"6", "the output could not be written (disk full, permission, name too long, "
                     "I/O error; nothing was renamed onto the target)"},
    ExitCodeDoc{"7", "optimize: the out-of-sample check missed the p_success target (3 takes "
                     "precedence)"},
    ExitCodeDoc{"8", "run under mpirun: a rank sent nothing for --mpi-timeout s, or failed; "
                     "FILE.partial is resumable with h2vtol run --resume FILE (at any rank count)"},
    ExitCodeDoc{"130 / 143", "run: stopped by SIGINT / SIGTERM; FILE.partial is resumable with "
                             "h2vtol run --resume FILE"},
};

}  // namespace

std::span<const ExitCodeDoc> exit_codes() { return kExitCodes; }

std::string exit_codes_text() {
  std::string out = "Exit codes:\n";
  // "  CODE       meaning", the meaning wrapped at 96 columns under itself.
  constexpr size_t kIndent = 13, kWidth = 96;
  for (const ExitCodeDoc& e : kExitCodes) {
    char code[16];
    std::snprintf(code, sizeof code, "  %-9s  ", e.code);
    std::string line = code;
    const std::string meaning = e.meaning;
    size_t at = 0;
    while (at < meaning.size()) {
      size_t end = meaning.find(' ', at);
      if (end == std::string::npos) end = meaning.size();
      const std::string word = meaning.substr(at, end - at);
      if (line.size() > kIndent && line.size() + 1 + word.size() > kWidth) {
        out += line + "\n";
        line = std::string(kIndent, ' ');
      } else if (line.size() > kIndent) {
        line += ' ';
      }
      line += word;
      at = end + 1;
    }
    out += line + "\n";
  }
  return out;
}

uint64_t parse_seed(const std::string& flag, const std::string& text) {
  uint64_t v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  const auto [ptr, ec] = std::from_chars(b, e, v);
  if (text.empty() || ec != std::errc() || ptr != e) {
    throw InputError(flag + " " + text + ": must be an integer in [0, 18446744073709551615] "
                     "(an unsigned 64-bit seed)");
  }
  return v;
}

CLI::Option* add_seed_option(CLI::App* app, std::string& seed_text, const std::string& help) {
  return app->add_option("--seed", seed_text, help + "; 0 to 18446744073709551615");
}

CLI::Option* add_progress_option(CLI::App* app, ProgressChoice& choice) {
  const std::map<std::string, ProgressChoice> names{
      {"auto", ProgressChoice::automatic}, {"always", ProgressChoice::always},
      {"never", ProgressChoice::never}};
  return app
      ->add_option("--progress", choice,
                   "progress on stderr: auto (only on a terminal, the default), always (on a "
                   "pipe or file: a line every 10 % of the samples or 30 s, with rate and ETA), "
                   "never")
      ->transform(CLI::CheckedTransformer(names, CLI::ignore_case));
}

ProgressDisplay progress_display(ProgressChoice choice) {
  const bool tty = isatty(fileno(stderr)) != 0;
  switch (choice) {
    case ProgressChoice::automatic: return {tty, tty};
    case ProgressChoice::always: return {true, tty};
    case ProgressChoice::never: return {false, false};
  }
  return {};
}

}  // namespace h2vtol::cli
