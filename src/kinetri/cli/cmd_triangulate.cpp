#include "kinetri/cli/commands.hpp"

namespace kinetri::cli {

void add_triangulate(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("triangulate", "Build the regular triangulation of a scene, print a summary, write an SVG");
  cmd->callback([&exit_code] { exit_code = kExitOk; });
}

}  // namespace kinetri::cli
