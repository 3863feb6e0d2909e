#pragma once
// The orbitctl command line: one CLI11 subcommand per job. Adding a subcommand means one
// add_*_command / run_* pair and one line in run_cli.

#include <iosfwd>

namespace orbitctl {

// Exit codes: 0 success, 1 the work itself failed, 2 usage or input error.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace orbitctl
