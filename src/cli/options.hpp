#pragma once
// One vocabulary for every command (docs: README "Using it"):
//   -j/--threads N   OpenMP threads (of each run, where several run), 1..1024
//   -J/--jobs N      runs at once (sweep, tradeoff, demo, reproduce)
//   -o/--out PATH    where the output goes; always honoured
//   --force          overwrite what exists (never "reuse" or "rerun")
//   --rerun          a study's points from scratch;  --resume RUN_DIR  continue a run
// Ranges print as integers where the option is one; old spellings are hidden aliases that warn
// (or, where the old word would now mean something else, a clear error).
#include <CLI/CLI.hpp>
#include <string>

namespace chute {

// Integer in [lo, hi]: "value 5000 is out of range; allowed: an integer in [1, 1024]".
CLI::Validator int_range(long long lo, long long hi);
// Number in [lo, hi] (shortest decimal form in the message).
CLI::Validator num_range(double lo, double hi);
CLI::Validator positive();      // > 0
CLI::Validator non_negative();  // >= 0

// -j/--threads, 1..1024.
CLI::Option* add_threads(CLI::App* c, int& v, const std::string& help);
// -J/--jobs, 1..1024.
CLI::Option* add_jobs(CLI::App* c, int& v, const std::string& help);
// A hidden old spelling of an option that still works: sets v and warns on stderr that
// `now` is the word (e.g. demo -p -> --jobs).
CLI::Option* add_deprecated_int(CLI::App* c, const std::string& names, int& v, const std::string& now,
                                CLI::Validator range);
// A hidden old flag that still works: sets v and warns.
CLI::Option* add_deprecated_flag(CLI::App* c, const std::string& names, bool& v, const std::string& now);
// A hidden old option refused with a message saying what to use instead (exit 2).
CLI::Option* add_retired_option(CLI::App* c, const std::string& names, const std::string& why);

// Adds `chutelab help [CMD]`.
void add_help_command(CLI::App& app);
// Adds the hidden `chutelab man`: the man page from every command's help (the build installs it).
void add_man_command(CLI::App& app);
// Parses the command line and returns the exit code of a parse failure, or -1 when the command
// ran (its callback exits itself). Unknown commands and options are named with a did-you-mean
// and exit 2; --help and --version exit 0; every other parse failure exits 2.
int parse_command_line(CLI::App& app, int argc, char** argv);

// The nearest of `names` to `word` by edit distance, "" when none is close.
std::string nearest_name(const std::string& word, const std::vector<std::string>& names);

}  // namespace chute
