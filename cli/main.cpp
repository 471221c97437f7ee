// facetray command-line entry point: dispatches to the self-registered subcommands (docs/cli.md).
#include <csignal>
#include <iostream>

#include "cli/command.hpp"
#include "facetray/version.hpp"
#include "geometry/error.hpp"

namespace facetray::cli {

std::vector<CommandEntry>& registry() {
  static std::vector<CommandEntry> commands;
  return commands;
}

Command::Command(std::string name, std::string description, std::function<void(CLI::App&)> setup) {
  registry().push_back({std::move(name), std::move(description), std::move(setup)});
}

}  // namespace facetray::cli

int main(int argc, char** argv) {
  // A write past `ulimit -f` then fails with EFBIG and takes the clean error path (no partial file), instead of
  // the default SIGXFSZ killing the process mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"facetray: ray-traced SRP and drag facet solver and table builder"};
  app.set_version_flag("--version", std::string("facetray ") + FACETRAY_VERSION);
  app.require_subcommand(1);
  // Static-init order across files is unspecified: sort so --help lists commands the same way every build.
  auto& commands = facetray::cli::registry();
  std::sort(commands.begin(), commands.end(), [](auto& a, auto& b) { return a.name < b.name; });
  for (auto& c : commands) c.setup(*app.add_subcommand(c.name, c.description));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11's own parse codes (100-127: an unknown option, a number that does not convert) are bad input: status 2,
    // as docs/cli.md promises. --help (0) and a command's RuntimeError (build's 130 / 143) keep theirs.
    const int code = app.exit(e);
    return code >= static_cast<int>(CLI::ExitCodes::IncorrectConstruction) &&
                   code <= static_cast<int>(CLI::ExitCodes::BaseClass)
               ? 2
               : code;
  } catch (const facetray::InputError& e) {
    std::cerr << "facetray: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "facetray: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
