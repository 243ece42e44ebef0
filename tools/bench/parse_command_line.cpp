#include "parse_command_line.h"

namespace brainshift::bench {

std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message naming the option
    return kExitUsage;
  }
  return std::nullopt;
}

}  // namespace brainshift::bench
