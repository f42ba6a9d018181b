#include "cli/options.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>

#include "io/scene.hpp"  // edit_distance
#include "model/number_text.hpp"

namespace chute {

namespace {

bool parse_integer(const std::string& s, long long* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *v = std::strtoll(s.c_str(), &end, 10);
  return errno == 0 && end && *end == '\0';
}

bool parse_number(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end && *end == '\0';
}

// Every name a command answers to: its subcommands (visible ones) or its options' long and
// short names.
std::vector<std::string> command_names(const CLI::App& app) {
  std::vector<std::string> v;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App* s) { return !s->get_group().empty(); }))
    v.push_back(s->get_name());
  return v;
}

std::vector<std::string> option_names(const CLI::App& app) {
  std::vector<std::string> v;
  for (const CLI::Option* o : app.get_options()) {
    if (o->get_group().empty()) continue;  // hidden: old spellings are not suggested
    for (const auto& l : o->get_lnames()) v.push_back("--" + l);
    for (const auto& s : o->get_snames()) v.push_back("-" + s);
  }
  return v;
}

std::string suggestion(const std::string& word, const std::vector<std::string>& names) {
  const std::string near = nearest_name(word, names);
  return near.empty() ? std::string() : "; did you mean '" + near + "'?";
}

int unknown_command(const CLI::App& app, const std::string& word) {
  std::fprintf(stderr, "error: unknown command '%s'%s (chutelab --help lists the commands)\n", word.c_str(),
               suggestion(word, command_names(app)).c_str());
  return 2;
}

// The innermost subcommand the parser had selected when it stopped.
const CLI::App* selected(const CLI::App& app) {
  const CLI::App* cur = &app;
  for (;;) {
    auto subs = cur->get_subcommands();
    if (subs.empty()) return cur;
    cur = subs.front();
  }
}

int unexpected_arguments(const CLI::App& app) {
  const CLI::App* cmd = selected(app);
  const std::string who = cmd == &app ? "chutelab" : "chutelab " + cmd->get_name();
  std::vector<std::string> extra = app.remaining(true);
  for (const std::string& a : extra) {
    if (a.size() > 1 && a[0] == '-') {
      const std::string flag = a.substr(0, a.find('='));
      std::fprintf(stderr, "error: %s: unknown option '%s'%s (chutelab help %s lists the options)\n", who.c_str(),
                   flag.c_str(), suggestion(flag, option_names(*cmd)).c_str(), cmd->get_name().c_str());
    } else {
      std::fprintf(stderr, "error: %s: unexpected argument '%s' (chutelab help %s lists the arguments)\n",
                   who.c_str(), a.c_str(), cmd->get_name().c_str());
    }
    return 2;  // the first is enough: the others may be its values
  }
  std::fprintf(stderr, "error: %s: unexpected arguments\n", who.c_str());
  return 2;
}

}  // namespace

std::string nearest_name(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& n : names) {
    const std::size_t d = edit_distance(word, n);
    if (d < best_d) best_d = d, best = n;
  }
  // Close: at most a third of the word's letters wrong (two always: a swapped pair).
  return best_d <= std::max<std::size_t>(2, word.size() / 3) ? best : std::string();
}

CLI::Validator int_range(long long lo, long long hi) {
  const std::string allowed = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, allowed](std::string& s) -> std::string {
        long long v = 0;
        if (!parse_integer(s, &v)) return "value " + s + " is not an integer; allowed: " + allowed;
        if (v < lo || v > hi) return "value " + s + " is out of range; allowed: " + allowed;
        return {};
      },
      "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

CLI::Validator num_range(double lo, double hi) {
  const std::string range = "[" + number_text(lo) + ", " + number_text(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        double v = 0;
        if (!parse_number(s, &v)) return "value " + s + " is not a number; allowed: a number in " + range;
        if (!(v >= lo && v <= hi)) return "value " + s + " is out of range; allowed: a number in " + range;
        return {};
      },
      range);
}

CLI::Validator positive() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double v = 0;
        if (!parse_number(s, &v) || !(v > 0) || !std::isfinite(v))
          return "value " + s + " is not allowed; allowed: a number > 0";
        return {};
      },
      "> 0");
}

CLI::Validator non_negative() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double v = 0;
        if (!parse_number(s, &v) || !(v >= 0) || !std::isfinite(v))
          return "value " + s + " is not allowed; allowed: a number >= 0";
        return {};
      },
      ">= 0");
}

CLI::Option* add_threads(CLI::App* c, int& v, const std::string& help) {
  return c->add_option("--threads,-j", v, help)->check(int_range(1, 1024));
}

CLI::Option* add_jobs(CLI::App* c, int& v, const std::string& help) {
  return c->add_option("--jobs,-J", v, help)->check(int_range(1, 1024));
}

CLI::Option* add_deprecated_int(CLI::App* c, const std::string& names, int& v, const std::string& now,
                                CLI::Validator range) {
  const std::string cmd = c->get_name();
  const std::string old = names.substr(0, names.find(','));
  auto* o = c->add_option_function<int>(
      names,
      [&v, cmd, old, now](const int& x) {
        v = x;
        std::fprintf(stderr, "warning: chutelab %s: %s is now %s (the old spelling will go)\n", cmd.c_str(),
                     old.c_str(), now.c_str());
      },
      "deprecated: " + now);
  o->check(range)->group("");
  return o;
}

CLI::Option* add_deprecated_flag(CLI::App* c, const std::string& names, bool& v, const std::string& now) {
  const std::string cmd = c->get_name();
  const std::string old = names.substr(0, names.find(','));
  auto* o = c->add_flag_callback(
      names,
      [&v, cmd, old, now] {
        v = true;
        std::fprintf(stderr, "warning: chutelab %s: %s is now %s (the old spelling will go)\n", cmd.c_str(),
                     old.c_str(), now.c_str());
      },
      "deprecated: " + now);
  o->group("");
  return o;
}

CLI::Option* add_retired_option(CLI::App* c, const std::string& names, const std::string& why) {
  const std::string name = names.substr(0, names.find(','));
  auto* o = c->add_option_function<std::string>(
      names, [name, why](const std::string&) { throw CLI::ValidationError(name, why); }, "retired: " + why);
  o->group("");
  return o;
}

void add_help_command(CLI::App& app) {
  auto cmd = std::make_shared<std::string>();
  auto* h = app.add_subcommand("help", "A command's options and arguments: chutelab help CMD");
  h->add_option("command", *cmd, "The command (default: the list of commands)");
  h->callback([&app, cmd] {
    // As --help prints them (the formatter directly: app.help() would give help's own).
    if (cmd->empty()) {
      std::fputs(app.get_formatter()->make_help(&app, app.get_name(), CLI::AppFormatMode::Normal).c_str(), stdout);
      std::exit(0);
    }
    for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; }))
      if (s->get_name() == *cmd) {
        std::fputs(s->help(app.get_name()).c_str(), stdout);
        std::exit(0);
      }
    std::exit(unknown_command(app, *cmd));
  });
}

namespace {
// Text as roff: backslashes doubled, a leading dot or quote kept literal.
std::string roff(const std::string& text) {
  std::string out;
  bool line_start = true;
  for (char c : text) {
    if (line_start && (c == '.' || c == '\'')) out += "\\&";
    if (c == '\\') out += "\\e";
    else out += c;
    line_start = c == '\n';
  }
  return out;
}
}  // namespace

void add_man_command(CLI::App& app) {
  auto* m = app.add_subcommand("man", "Internal: the man page (roff), written from every command's --help");
  m->group("");  // hidden
  m->callback([&app] {
    std::printf(".TH CHUTELAB 1 \"\" \"chutelab %s\" \"User Commands\"\n", CHUTELAB_VERSION);
    std::printf(".SH NAME\nchutelab \\- %s\n", roff(app.get_description()).c_str());
    std::printf(".SH SYNOPSIS\n.B chutelab\n\\fICOMMAND\\fR [\\fIOPTIONS\\fR]\n");
    std::printf(".SH DESCRIPTION\nEvery command prints the text below with \\fBchutelab help COMMAND\\fR. Exit codes: 0 "
                "done, 1 an unexpected failure, 2 bad input (nothing written), 3 interrupted (resumable), 4 stopped by a "
                "health check, 5 the disk filled up (resumable from the newest checkpoint).\n");
    std::printf(".SH COMMANDS\n");
    for (const CLI::App* s : app.get_subcommands([](const CLI::App* s) { return !s->get_group().empty(); })) {
      std::printf(".SS %s\n.nf\n%s.fi\n", s->get_name().c_str(), roff(s->help("chutelab")).c_str());
    }
    std::printf(".SH SEE ALSO\nREADME.md and docs/ (installed in share/doc/chutelab)\n");
    std::exit(0);
  });
}

int parse_command_line(CLI::App& app, int argc, char** argv) {
  // The command word first: a misspelt one is named (CLI11 would only say a command is needed).
  if (argc >= 2 && argv[1][0] != '-') {
    bool known = false;
    for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; }))
      known = known || s->get_name() == argv[1];
    if (!known) return unknown_command(app, argv[1]);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ExtrasError&) {
    return unexpected_arguments(app);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    const CLI::App* cmd = selected(app);
    if (cmd == &app) {
      std::fprintf(stderr, "error: %s (chutelab --help lists the commands)\n",
                   argc < 2 ? "a command is required" : e.what());
    } else {
      std::fprintf(stderr, "error: chutelab %s: %s (chutelab help %s lists the options)\n", cmd->get_name().c_str(),
                   e.what(), cmd->get_name().c_str());
    }
    return 2;
  }
  return -1;
}

}  // namespace chute
