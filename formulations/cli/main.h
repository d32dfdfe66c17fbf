// The steplab program as a library function: everything `steplab` does
// (subcommands simulate, compare, sweep, capability, export-qp, plan,
// solve-qp; docs/cli.md), with every controller registered in the process,
// the built-in dcm and ismpc and any a downstream executable registers with
// STEPLAB_REGISTER_CONTROLLER (cli/controller_registry.h). A downstream
// project links steplab::cli and writes
//
//   #include <steplab/cli/controller_registry.h>
//   #include <steplab/cli/main.h>
//   STEPLAB_REGISTER_CONTROLLER(mine, MakeMine);
//   int main(int argc, char** argv) { return steplab::cli::Main(argc, argv); }
//
// to get the whole command line with its controller
// (tests/install/downstream/my_controller.cc). `compare` and `sweep` run
// their child runs by re-executing the running executable (/proc/self/exe)
// with a subcommand's argv (`<exe> simulate SCENARIO --controller ...`), so
// that the children know the same controllers: an executable that does more
// than call Main must still hand such an argv to Main.
#ifndef STEPLAB_CLI_MAIN_H_
#define STEPLAB_CLI_MAIN_H_

namespace steplab::cli {

// argv[0] is the program name, argv[1] the subcommand. Returns the exit
// status: 0 success, 2 bad input (message on stderr, nothing written),
// 1 other failure; never throws.
int Main(int argc, char** argv);

}  // namespace steplab::cli

#endif  // STEPLAB_CLI_MAIN_H_
