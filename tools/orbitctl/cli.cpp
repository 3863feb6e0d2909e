#include "cli.hpp"

#include <CLI/CLI.hpp>
#include <exception>
#include <new>
#include <ostream>

#include "analyze_command.hpp"
#include "calibrate_command.hpp"

#ifndef ORBITCTL_VERSION
#define ORBITCTL_VERSION "unknown"
#endif

namespace orbitctl {

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"orbitctl: commissioning and offline-analysis tool for orbitmon", "orbitctl"};
  app.set_version_flag("--version", ORBITCTL_VERSION);
  app.require_subcommand(0, 1);

  AnalyzeOptions analyze;
  const CLI::App& analyze_cmd = add_analyze_command(app, analyze);
  CalibrateOptions calibrate;
  const CLI::App& calibrate_cmd = add_calibrate_command(app, calibrate);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
      return app.exit(e, out, err);  // --help, --version
    }
    err << "orbitctl: " << e.what() << " (run 'orbitctl --help' for usage)\n";
    return kExitUsage;
  }

  try {
    if (analyze_cmd.parsed()) return run_analyze(analyze, out, err);
    if (calibrate_cmd.parsed()) return run_calibrate(calibrate, out, err);
  } catch (const std::bad_alloc&) {
    err << "orbitctl: out of memory\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    err << "orbitctl: internal error: " << e.what() << '\n';
    return kExitFailure;
  }

  err << app.help();
  return kExitUsage;
}

}  // namespace orbitctl
