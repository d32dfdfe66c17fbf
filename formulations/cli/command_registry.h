// Subcommands of the steplab program (cli::Main, cli/main.h), registered from
// their own files so that a module adds a command without editing main.cc.
// A file formulations/cli/plan_command.cc does:
//
//   void AddPlanCommand(CLI::App& app) {
//     CLI::App* cmd = app.add_subcommand("plan", "Plan footsteps ...");
//     ...options...
//     cmd->callback([=] { ... });  // throw scenario::InputError for bad input
//   }
//   STEPLAB_REGISTER_COMMAND(plan, AddPlanCommand);
//
// cli::Main adds the registered commands in name order and maps what a
// callback throws to the exit status: scenario::InputError → 2 (message on
// stderr), cli::ExitStatus → its code, any other std::exception → 1. The
// macro also defines an anchor function, steplab_cli_link_command_<name>,
// which the build's generated builtins.cc calls (cli/builtins.h), so that a
// command in the static library is never dropped by the linker.
#ifndef STEPLAB_CLI_COMMAND_REGISTRY_H_
#define STEPLAB_CLI_COMMAND_REGISTRY_H_

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace steplab::cli {

using CommandAdder = void (*)(CLI::App& app);

struct CommandRegistration {
  std::string name;
  CommandAdder add;
};

inline std::vector<CommandRegistration>& CommandRegistry() {
  static std::vector<CommandRegistration> registry;
  return registry;
}

struct CommandRegistrar {
  CommandRegistrar(const char* name, CommandAdder add) {
    CommandRegistry().push_back({name, add});
  }
};

// Thrown by a command to end with a given exit status (message on stderr
// unless empty).
class ExitStatus : public std::runtime_error {
 public:
  ExitStatus(int code, const std::string& message) : std::runtime_error(message), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

}  // namespace steplab::cli

#define STEPLAB_REGISTER_COMMAND(name, adder)         \
  extern "C" void steplab_cli_link_command_##name() {} \
  static const ::steplab::cli::CommandRegistrar steplab_command_##name(#name, adder)

#endif  // STEPLAB_CLI_COMMAND_REGISTRY_H_
