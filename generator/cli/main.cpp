// stvkc: the command-line front end of the precompiler. Every command's options are declared
// here, the only file that includes CLI11 (a slow header); cmd_*.cpp do the work.
//
// Exit codes: 0 success (and --help, --version), 1 bad input (stvkc::Error: a scene, mesh or
// model that cannot be used), 2 bad usage (the command line itself), 3 an internal error.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <functional>
#include <memory>
#include <new>
#include <regex>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "report/report_bases.hpp"
#include "schema/settings.hpp"
#include "stvk/table_layout.hpp"

namespace {

using namespace stvkc;

constexpr int kBadUsage = 2;

// A choice of schema/settings.toml, as CLI11 checks it: one of the setting's values.
CLI::IsMember one_of(const schema::Setting<std::string_view>& s) {
  return CLI::IsMember(std::vector<std::string>(s.values.begin(), s.values.end()));
}

// Checks a whole number >= min on the text as typed, before CLI11 converts it, so "2.5", "4x"
// and "four" are refused with one message instead of being truncated or wrapped around.
CLI::Validator whole_number(int min) {
  // No description: it would be appended to the type name in the help ("N:..."); each option's
  // help text states its range instead.
  return CLI::Validator(
      [min](std::string& text) -> std::string {
        int x = 0;
        const char* end = text.data() + text.size();
        const auto [last, ec] = std::from_chars(text.data(), end, x);
        if (ec != std::errc() || last != end || x < min)
          return fmt::format("needs a whole number >= {}, not '{}'", min, text);
        return {};
      },
      "");
}

// The C4 layouts themselves (stvk::kC4LayoutNames), without codegen.c4_layout's chooser `auto`.
CLI::IsMember one_of_c4_layouts() {
  return CLI::IsMember(
      std::vector<std::string>(stvk::kC4LayoutNames.begin(), stvk::kC4LayoutNames.end()));
}

std::vector<std::string> report_basis_names() {
  std::vector<std::string> names;
  for (const ReportBasis& b : kReportBases) names.emplace_back(b.name);
  return names;
}

// A command: its options live in `args`, filled by the parse; `run` is called only after the
// whole command line parsed.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// Options are bound to a shared object the run closure keeps alive.
template <typename Args>
Command command(CLI::App& parent, const char* name, const char* description,
                const std::shared_ptr<Args>& args, int (*run)(const Args&)) {
  return {parent.add_subcommand(name, description), [args, run] { return run(*args); }};
}

void add_scene(CLI::App& c, std::string& scene) {
  c.add_option("SCENE", scene, "the scene file (.toml)")->type_name("")->required();
}

void add_solve_choice(CLI::App& c, SolveChoice& choice) {
  c.add_flag("--full", choice.full, "solve the full-space reference (the FEM mesh)");
  c.add_flag("--reduced", choice.reduced, "solve the reduced model");
  c.add_option("--model", choice.model,
               "with --reduced: a saved model (MODEL.json) instead of precomputing one")
      ->type_name("MODEL.json");
  c.add_flag("--quiet", choice.quiet, "no progress on stderr");
}

Command add_modes(CLI::App& parent) {
  auto a = std::make_shared<ModesArgs>();
  Command c = command(parent, "modes", "natural frequencies (Hz) of the constrained linear model",
                      a, cmd_modes);
  add_scene(*c.app, a->scene);
  c.app->add_option("-n", a->n, "how many of the lowest modes (>= 1)")
      ->type_name("N")
      ->check(whole_number(1));
  return c;
}

Command add_precompute(CLI::App& parent) {
  auto a = std::make_shared<PrecomputeArgs>();
  Command c = command(parent, "precompute",
                      "basis and coefficients into a model file, or cut a saved model to --size r",
                      a, cmd_precompute);
  c.app->add_option("INPUT", a->input, "the scene (.toml), or a model file (.json) to cut")
      ->type_name("")
      ->required();
  c.app->add_option("-o", a->out, "the model to write: NAME or NAME.json (NAME.bin goes beside it)")
      ->type_name("NAME")
      ->required();
  c.app
      ->add_option("--size", a->size,
                   "r, the number of reduced coordinates (>= 1; default: the scene's basis.size)")
      ->type_name("r")
      ->check(whole_number(1))
      ->default_str("");
  c.app->add_option("--threads", a->threads, "worker threads of the coefficients (0: all cores)")
      ->type_name("N")
      ->check(whole_number(0));
  c.app->add_flag("--quiet", a->quiet, "no progress on stderr");
  c.app
      ->add_option("--depfile", a->depfile,
                   "also write a Make-style list of every file the model was built from (for a "
                   "build system: CMake's DEPFILE, Ninja's depfile)")
      ->type_name("FILE");
  return c;
}

Command add_inputs(CLI::App& parent) {
  auto a = std::make_shared<InputsArgs>();
  Command c = command(parent, "inputs",
                      "every file a model of the scene is built from, one path a line (for build "
                      "systems)",
                      a, cmd_inputs);
  add_scene(*c.app, a->scene);
  return c;
}

Command add_generate(CLI::App& parent) {
  auto a = std::make_shared<GenerateArgs>();
  Command c =
      command(parent, "generate", "C++ source of a model (Jinja2 templates)", a, cmd_generate);
  c.app->add_option("MODEL", a->model, "the model file (MODEL.json from stvkc precompute)")
      ->type_name("")
      ->required();
  c.app->add_option("-o", a->out_dir, "the folder to write the source into")
      ->type_name("DIR")
      ->required();
  // The renderer's choices, checked here so a typo is a usage error before Python starts.
  c.app->add_option("--form", a->form, "the kernel form (default: the model's codegen.form)")
      ->type_name("FORM")
      ->check(one_of(schema::codegen_form));
  c.app->add_option("--scalar", a->scalar, "the scalar type (default: the model's codegen.scalar)")
      ->type_name("SCALAR")
      ->check(one_of(schema::codegen_scalar));
  c.app
      ->add_option("--name", a->name,
                   "namespace stvk::models::NAME and file names (default: the model's name)")
      ->type_name("NAME");
  c.app->add_option("--c4-layout", a->c4_layout, "the table form's C4 layout (default: by r)")
      ->type_name("LAYOUT")
      ->check(one_of(schema::codegen_c4_layout));
  return c;
}

Command add_layout(CLI::App& parent) {
  auto a = std::make_shared<LayoutArgs>();
  Command c =
      command(parent, "layout",
              "a model's tables laid out for the renderer (stvk/table_layout.hpp)", a, cmd_layout);
  c.app->add_option("MODEL", a->model, "the model file (MODEL.json)")->type_name("")->required();
  c.app->add_option("-o", a->out, "the layout file to write")->type_name("FILE")->required();
  c.app->add_option("--scalar", a->scalar, "the generated code's scalar type")
      ->type_name("SCALAR")
      ->check(one_of(schema::codegen_scalar));
  c.app->add_option("--c4-layout", a->c4_layout, "the C4 layout (default: no tables)")
      ->type_name("LAYOUT")
      ->check(one_of_c4_layouts());
  c.app->add_option("--name", a->name, "the name the code is generated under, to be checked")
      ->type_name("NAME");
  return c;
}

Command add_report(CLI::App& parent) {
  auto a = std::make_shared<ReportArgs>(default_report_args());
  Command c = command(parent, "report",
                      "error against run time: full space vs generated solvers and baselines", a,
                      cmd_report);
  add_scene(*c.app, a->scene);
  // One comma-separated argument per option (allow_extra_args off), so "--sizes 5,10 SCENE"
  // leaves the scene alone.
  c.app->add_option("--sizes", a->sizes, "the sizes r to compare, comma-separated (each >= 1)")
      ->type_name("r")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->check(whole_number(1));
  c.app
      ->add_option("--bases", a->bases,
                   "the bases to compare, comma-separated: lma (linear modes), md (modes and "
                   "modal derivatives), mdl (modes, derivatives and the static response to each "
                   "load)")
      ->type_name("BASIS")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->check(CLI::IsMember(report_basis_names()));
  c.app
      ->add_option("-o", a->out_dir,
                   "the folder for the outputs (default: out/report/<scene folder>)")
      ->type_name("DIR");
  c.app
      ->add_option("--projection-steps", a->projection_steps,
                   "steps the projection baseline is timed on (>= 1)")
      ->type_name("N")
      ->check(whole_number(1));
  c.app->add_flag("--quiet", a->quiet, "no progress on stderr");
  c.app->add_flag("--no-plots", a->no_plots, "no plots or animation, only the table and CSV");
  return c;
}

Command add_static(CLI::App& parent) {
  auto a = std::make_shared<StaticArgs>();
  Command c = command(parent, "static", "static equilibrium under the loads active at t = 0", a,
                      cmd_static);
  add_scene(*c.app, a->scene);
  add_solve_choice(*c.app, a->choice);
  c.app->add_option("-o", a->out, "the displacement CSV to write")->type_name("FILE");
  return c;
}

Command add_simulate(CLI::App& parent) {
  auto a = std::make_shared<SimulateArgs>();
  Command c =
      command(parent, "simulate", "time integration over the scene's steps", a, cmd_simulate);
  add_scene(*c.app, a->scene);
  add_solve_choice(*c.app, a->choice);
  c.app->add_option("-o", a->out, "the trajectory CSV to write (a row per step)")
      ->type_name("FILE")
      ->required();
  c.app->add_option("--vtk", a->vtk_dir, "also write a ParaView series (.pvd + .vtu) into DIR")
      ->type_name("DIR");
  c.app->add_option("--vtk-every", a->vtk_every, "with --vtk: a frame every N steps (>= 1)")
      ->type_name("N")
      ->check(whole_number(1));
  return c;
}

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
  // ArgumentMismatch::AtMost: a one-value option given twice; refused rather than the last one
  // silently winning, since a command line that says two things is more likely a mistake.
  static const std::regex repeated(R"(^(\S+): At Most 1 required but received \d+$)");
  if (std::regex_match(what, m, repeated))
    return fmt::format("option {} is given more than once", m[1].str());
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

  const std::vector<Command> commands = {add_modes(app),    add_precompute(app), add_inputs(app),
                                         add_generate(app), add_layout(app),     add_report(app),
                                         add_static(app),   add_simulate(app)};

  for (const Command& c : commands) c.app->group("Commands");
  // Set after the commands, which would inherit it: their help ends with their options.
  app.footer(
      "Run 'stvkc COMMAND --help' for the options of one command; docs/commands.md documents "
      "them all.");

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
