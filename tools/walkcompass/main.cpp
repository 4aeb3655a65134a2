// walkcompass — in which direction is the person carrying this phone walking?
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "options.hpp"
#include "walkcompass/io/input_error.hpp"
#include "walkcompass/version.h"

int main(int argc, char** argv) {
  CLI::App app{
      "walkcompass: the walking direction of a person from the phone they carry (palm, pocket,\n"
      "swinging hand or at the ear, held any way), after WalkCompass (MobiSys 2014).\n"
      "Units: seconds, m/s^2, rad/s, microtesla; directions are unit vectors in the phone's\n"
      "frame (x right of the screen, y to its top edge, z out of the screen), headings are\n"
      "degrees clockwise from north.\n\n"
      "  walkcompass run TRACE            walking direction at every heel strike (CSV)\n"
      "  walkcompass batch DIR... -o OUT  the same for every recording found, in parallel\n"
      "  walkcompass eval CORPUS          accuracy against ground truth, per placement\n"
      "  walkcompass hwa CORPUS           human-walk analysis: acceleration around heel strikes\n"
      "  walkcompass simulate -o DIR      a synthetic walk with exact truth\n"
      "  walkcompass geomag --lat --lon   the Earth's magnetic field (WMM2025) at a place and date\n"
      "  walkcompass info PATH            what a recording is (any supported format)\n"
      "  walkcompass convert PATH -o DIR  any supported recording as a walkcompass trace\n\n"
      "Bad rows are skipped and counted (summary on stderr; --strict makes them errors):\n"
      "docs/bad-input.md.\n\n"
      "Exit codes: 0 success; 1 some recordings failed (or another runtime error);\n"
      "2 bad input or usage (unknown option, value out of range, unreadable file).\n"};
  app.set_version_flag("--version", std::string("walkcompass ") + WALKCOMPASS_VERSION);
  app.require_subcommand(1);
  walkcompass::cli::register_run(app);
  walkcompass::cli::register_batch(app);
  walkcompass::cli::register_eval(app);
  walkcompass::cli::register_hwa(app);
  walkcompass::cli::register_simulate(app);
  walkcompass::cli::register_geomag(app);
  walkcompass::cli::register_info(app);
  walkcompass::cli::register_convert(app);
  walkcompass::cli::register_report(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11's own codes for usage errors (100 and above: 105-109 for a bad command line) become
    // 2; --help and --version exit with 0, a command's CLI::RuntimeError with its own code.
    const int code = app.exit(e);
    return code >= static_cast<int>(CLI::ExitCodes::IncorrectConstruction) ? 2 : code;
  } catch (const walkcompass::cli::UsageError& e) {
    std::cerr << "walkcompass: error: " << e.what() << '\n';
    return 2;
  } catch (const walkcompass::InputError& e) {
    std::cerr << "walkcompass: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "walkcompass: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
