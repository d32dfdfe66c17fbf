// The steplab executable: cli::Main (cli/main.h) with the built-in
// controllers.
#include "cli/main.h"

int main(int argc, char** argv) { return steplab::cli::Main(argc, argv); }
