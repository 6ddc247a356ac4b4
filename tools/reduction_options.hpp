#pragma once
// The reduction chain's flags (polar motion, deflection, grid, sigmas, calibration), shared by
// `meridian reduce` and `meridian solve`: they fill a meridian::ReductionRequest, and register
// their request fields so that library messages name the flags.
#include <CLI/CLI.hpp>

#include "field_flags.hpp"
#include "meridian/geodesy/reduction_request.hpp"

namespace meridian::cli {

void add_reduction_options(CLI::App* cmd, ReductionRequest& r, FieldFlags& f);

}  // namespace meridian::cli
