// kinetri: the command-line entry point. Subcommands live in cmd_*.cpp.
#include <iostream>

#include "kinetri/cli/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"kinetri: event-driven disc simulation on a kinetic regular triangulation, "
               "with exact verification of every double decision"};
  app.require_subcommand(1);
  int exit_code = kinetri::cli::kExitOk;
  kinetri::cli::add_triangulate(app, exit_code);
  kinetri::cli::add_run(app, exit_code);
  kinetri::cli::add_streams(app, exit_code);
  kinetri::cli::add_campaign(app, exit_code);
  kinetri::cli::add_verify(app, exit_code);
  kinetri::cli::add_trade(app, exit_code);
  kinetri::cli::add_extremes(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kinetri::cli::kExitBadInput;
  }
  return exit_code;
}
