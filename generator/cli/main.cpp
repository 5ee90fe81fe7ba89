// stvkc: the command-line front end of the precompiler.
//
// Exit codes: 0 success (and --help, --version), 1 bad input (stvkc::Error: a scene, mesh or
// model that cannot be used), 2 bad usage (the command line itself), 3 an internal error.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstring>
#include <memory>
#include <new>
#include <regex>
#include <string>
#include <vector>

#include "cli/commands.hpp"

namespace {

using namespace stvkc;

constexpr int kBadUsage = 2;

std::string command_list(const std::vector<Command>& commands) {
  std::string names;
  for (const Command& c : commands) names += (names.empty() ? "" : ", ") + c.app->get_name();
  return names;
}

// CLI11's message, in the project's words where it has a fixed shape; anything else as CLI11
// says it.
std::string parse_error_message(const CLI::ParseError& e, const CLI::App& app) {
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    // Recursive: an unknown option before the command is left over at the top level.
    const std::vector<std::string> extra = app.remaining(true);
    if (!extra.empty()) {
      const bool option = !extra.front().empty() && extra.front()[0] == '-';
      return fmt::format("{} {}", option ? "unknown option" : "unexpected argument",
                         fmt::join(extra, " "));
    }
  }
  // ArgumentMismatch::TypedAtLeast: "-n: 1 required N missing", an option given without a value.
  static const std::regex missing(R"(^(\S+): \d+ required .* missing$)");
  std::cmatch m;
  const char* what = e.what();
  if (std::regex_match(what, m, missing)) return fmt::format("option {} needs a value", m[1].str());
  return what;
}

// A parse error or UsageError: what was wrong, the command's one-line usage, and where the rest
// is. Short on purpose, so the message is not lost above a screen of help.
int bad_usage(const CLI::Formatter& formatter, const CLI::App& app, const CLI::App* command,
              const std::string& message) {
  if (command) {
    const std::string name = "stvkc " + command->get_name();
    fmt::print(stderr, "{}: {}\n{}Run '{} --help' for its options.\n", name, message,
               formatter.make_usage(command, name), name);
  } else {
    fmt::print(stderr, "stvkc: {}\n{}Run 'stvkc --help' for the commands.\n", message,
               formatter.make_usage(&app, "stvkc"));
  }
  return kBadUsage;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "stvkc: the precompiler of reduced-order StVK deformable models (scene -> model file -> "
      "C++ solver)",
      "stvkc"};
  // Every option's help shows its default; defaults are captured when an option is added, so this
  // must precede the commands (they inherit it).
  app.option_defaults()->always_capture_default();
  auto formatter = std::make_shared<CLI::Formatter>();
  formatter->label("Usage", "usage");
  formatter->label("SUBCOMMAND", "COMMAND");
  formatter->label("Subcommands", "Commands");
  formatter->column_width(30);
  app.formatter(formatter);
  app.set_help_flag("-h,--help", "print this help and exit");
  app.set_version_flag("--version", std::string("stvkc ") + STVKC_VERSION,
                       "print the version and exit");
  app.require_subcommand(1);
  app.footer(
      "Run 'stvkc COMMAND --help' for the options of one command; the README documents "
      "them all.");

  const std::vector<Command> commands = {add_modes(app),  add_precompute(app), add_generate(app),
                                         add_report(app), add_static(app),     add_simulate(app)};

  for (const Command& c : commands) c.app->group("Commands");
  // After the commands, which would inherit it.
  app.footer(
      "Run 'stvkc COMMAND --help' for the options of one command; the README documents them "
      "all.");

  // The first word that is not an option names the command (the top level has only flags).
  // CLI11 would report an unknown one as "a subcommand is required"; say what it is instead.
  // `stvkc help [COMMAND]` is kept from the old front end as a spelling of --help.
  std::vector<std::string> args(argv + 1, argv + argc);
  const auto first = std::find_if(args.begin(), args.end(),
                                  [](const std::string& a) { return a.empty() || a[0] != '-'; });
  if (first != args.end() && *first == "help") {
    args.erase(first);
    args.emplace_back("--help");
  } else if (first != args.end()) {
    const bool known = std::any_of(commands.begin(), commands.end(),
                                   [&](const Command& c) { return c.app->get_name() == *first; });
    if (!known)
      return bad_usage(
          *formatter, app, nullptr,
          fmt::format("unknown command '{}'; the commands are {}", *first, command_list(commands)));
  }

  try {
    // CLI11 consumes a reversed vector (it pops from the back).
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    fmt::print("{}", app.help());
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    fmt::print("{}", app.help("", CLI::AppFormatMode::All));
    return 0;
  } catch (const CLI::CallForVersion& e) {
    fmt::print("{}\n", e.what());
    return 0;
  } catch (const CLI::ParseError& e) {
    const auto parsed = app.get_subcommands();
    const CLI::App* command = parsed.empty() ? nullptr : parsed.front();
    if (command) return bad_usage(*formatter, app, command, parse_error_message(e, app));
    // Before a command, CLI11 reports "a subcommand is required" even for an unknown option.
    const std::vector<std::string> extra = app.remaining();
    if (!extra.empty())
      return bad_usage(*formatter, app, nullptr,
                       fmt::format("unknown option {}", fmt::join(extra, " ")));
    return bad_usage(*formatter, app, nullptr,
                     fmt::format("no command given; one of {}", command_list(commands)));
  }

  const auto chosen = std::find_if(commands.begin(), commands.end(),
                                   [](const Command& c) { return c.app->parsed(); });
  const std::string name = chosen->app->get_name();
  try {
    return chosen->run();
  } catch (const UsageError& e) {
    return bad_usage(*formatter, app, chosen->app, e.what());
  } catch (const Error& e) {
    fmt::print(stderr, "stvkc {}: error: {}\n", name, e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "stvkc {}: error: out of memory; use a smaller mesh or basis\n", name);
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "stvkc {}: internal error: {}; please report it with the scene\n", name,
               e.what());
    return 3;
  }
}
