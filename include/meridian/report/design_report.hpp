#pragma once
// Presentation of a schedule design (meridian design, design/design.hpp): JSON text, a table and a
// plot of azimuth sigma against sequence length per schedule family.
#include <string>

#include "meridian/design/design.hpp"
#include "meridian/design/optimize.hpp"
#include "meridian/design/requests.hpp"
#include "meridian/model/scenario.hpp"

namespace meridian::inline report {

/// `estimator`: the name shown (ols or gls).
/// With `optimized` (design --optimize): also the optimised schedule (JSON key "optimized").
std::string design_json(const Scenario& sc, const DesignResult& r, const DesignOptions& opt,
                        const std::string& estimator, const OptimizedSchedule* optimized = nullptr);
std::string design_table(const Scenario& sc, const DesignResult& r, const DesignOptions& opt,
                         const std::string& estimator, const OptimizedSchedule* optimized = nullptr);
/// Sigma against total time for each family, with the target (gnuplot; SVG or PNG), atomically.
/// With opt.total_s (r evaluated at that one length): the curves up to it, each family's point at
/// it, and with `optimized` the optimised schedule's; the axes span what is drawn.
void design_plot(const std::string& path, const Scenario& sc, const DesignResult& r, const DesignOptions& opt,
                 const std::string& estimator, const OptimizedSchedule* optimized = nullptr);
/// What `design` makes of an outcome: the plot written to `plot` ("" = none), then the text, the
/// JSON object and a newline or the table. `estimator` as above.
std::string design_output(const DesignOutcome& d, const std::string& estimator, const std::string& plot, bool json);

}  // namespace meridian::inline report
