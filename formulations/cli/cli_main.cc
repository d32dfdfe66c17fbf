// cli::Main (cli/main.h): the steplab program. Subcommands come from
// formulations/cli/*_command.cc (cli/command_registry.h).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <iostream>
#include <string>

#include "cli/builtins.h"
#include "cli/command_registry.h"
#include "cli/main.h"
#include "cli/version.h"
#include "qp/mat_io.h"
#include "scenario/input_error.h"

namespace steplab::cli {

int Main(int argc, char** argv) {
  LinkBuiltins();  // the built-in commands and controllers, from the static library
  CLI::App app{
      "steplab: humanoid push-recovery controllers (DCM with step adapter, IS-MPC) as sparse\n"
      "QP/NLP formulations, run on a linear-inverted-pendulum plant.\n"
      "Units: lengths in m, times in s, forces in N, angles in degrees unless stated.",
      "steplab"};
  // --version prints and exits 0 (CLI11 throws CallForVersion, handled below).
  app.set_version_flag("--version", VersionText(), "Print the steplab version and git commit");
  app.require_subcommand(1);
  std::vector<CommandRegistration> commands = CommandRegistry();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& c : commands) c.add(app);
  // A misspelt subcommand: name it (CLI11 would only say one is required).
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : "|") + sub->get_name();
    }
    if (!known) {
      std::cerr << "steplab: expected a subcommand (" << names << "), got '" << argv[1]
                << "'; see steplab --help\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the parse error
    return code == 0 ? 0 : 2;
  } catch (const scenario::InputError& e) {
    std::cerr << "steplab: " << e.what() << "\n";
    return 2;
  } catch (const qp::MatFileError& e) {  // a QP file that cannot be read or written
    std::cerr << "steplab: " << e.what() << "\n";
    return 2;
  } catch (const ExitStatus& e) {
    if (*e.what() != '\0') std::cerr << "steplab: " << e.what() << "\n";
    return e.code();
  } catch (const std::exception& e) {
    std::cerr << "steplab: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace steplab::cli
