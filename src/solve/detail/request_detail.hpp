#pragma once
// Internal to the solve module: a SolveRequest resolved to a solver configuration and an open log
// reader. solve_log (solve_request.cpp) and solve_log_live (online.cpp) share it, so that both read
// the same columns with the same settings and build the same solver.
#include <memory>
#include <string>

#include "meridian/io/input_stream.hpp"
#include "meridian/io/log.hpp"
#include "meridian/solve/alignment.hpp"
#include "meridian/solve/solve.hpp"
#include "meridian/solve/solve_request.hpp"
#include "meridian/solve/strapdown.hpp"

namespace meridian::inline solve::detail {

struct PreparedSolve {
  SolveOutcome out;  ///< site, schedule and noise source filled; no solution yet
  bool strapdown = false;
  SingleAxisConfig single_axis;       ///< !strapdown
  StrapdownConfig strap;              ///< strapdown
  AlignmentOptions alignment;         ///< strapdown
  std::unique_ptr<LogReader> reader;  ///< null when prepared without opening the log
  std::string solver_source;          ///< the name the solver gives the log in its messages
};

/// Loads the scenario, merges its [log], checks the settings, resolves site, time, noise and
/// columns, builds the solver's configuration and opens the log with `follow` in its format
/// (open_log false: the configuration only, reader null; the log is not looked at).
PreparedSolve prepare_solve(const SolveRequest& request, const FollowOptions& follow, bool open_log = true);

}  // namespace meridian::inline solve::detail
