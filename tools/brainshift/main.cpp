// brainshift: command-line front end. Parses, calls the library, maps errors to exit codes.
#include <iostream>

#include "commands.h"
#include "core/error.h"

#ifndef BRAINSHIFT_VERSION
#define BRAINSHIFT_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace brainshift;
  // Slicer discovers CLI modules by running `<exe> --xml`.
  if (argc == 2 && std::string(argv[1]) == "--xml") {
    std::cout << cli::registerXml();
    return kExitOk;
  }
  CLI::App app{"brainshift: biomechanical brain-shift registration (LPS, mm, s, Pa)"};
  app.set_version_flag("--version", std::string("brainshift ") + BRAINSHIFT_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 ok, 1 internal error, 2 bad command line, 3 unusable input,\n"
      "            4 computation failed with a status (e.g. invalid mesh), 5 output not written.");
  cli::addPhantomCommand(app);
  cli::addMeshCommand(app);
  cli::addSolveCommand(app);
  cli::addRegisterCommand(app);
  cli::addWarpCommand(app);
  cli::addReportCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message naming the option
    return kExitUsage;
  } catch (const InputError& e) {
    std::cerr << "brainshift: input error: " << e.what() << "\n";
    return kExitInput;
  } catch (const cli::NumericalFailure& e) {
    std::cerr << "brainshift: " << e.what() << "\n";
    return kExitNumerical;
  } catch (const OutputError& e) {
    std::cerr << "brainshift: output error: " << e.what() << "\n";
    return kExitOutput;
  } catch (const std::exception& e) {
    std::cerr << "brainshift: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitOk;
}
