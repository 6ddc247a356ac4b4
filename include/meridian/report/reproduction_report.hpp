#pragma once
// `meridian reproduce`: the report's numbers (design/reproduction.hpp) as Markdown, and its plots.
#include <string>

#include "meridian/design/reproduction.hpp"

namespace meridian::inline report {

/// The Markdown page (docs/reproduction.md); its pictures are linked as
/// reproduction/<name>.<plot_format> (svg or png).
std::string reproduction_markdown(const ReproductionData& d, const std::string& plot_format = "svg");
/// The four plots into `folder` (which must exist) as <name>.<plot_format>, each atomically.
void write_reproduction_plots(const std::string& folder, const ReproductionData& d,
                              const std::string& plot_format = "svg");
/// `meridian reproduce`: reproduce_report() as folder/reproduction.md and, with plots, the plots in
/// folder/reproduction/ (folders created); returns what was written ("wrote /abs/reproduction.md
/// and 4 plots in /abs/reproduction/ (svg)").
std::string write_reproduction(const std::string& folder, const std::string& plot_format, bool plots);

}  // namespace meridian::inline report
