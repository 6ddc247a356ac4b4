#pragma once
// Plots through gnuplot (Debian gnuplot-nox): SVG or PNG chosen by the output file's extension.
//
// Every plot goes through run_gnuplot(), the one place that launches gnuplot: it is spawned with an
// argument vector (never a shell), inside a private temporary folder (mkdtemp) where the script, the
// data and the picture have fixed names, so no path is ever pasted into gnuplot source. The picture
// is then written into place atomically; a failed plot leaves nothing behind. Text from the user
// (titles built from file names) enters a script only through gp_quote() / gp_text().
//
// One look for every plot, set by run_gnuplot() before a script runs: one font (plot.cpp), the
// enhanced terminal (so tick formats such as '10^{%T}' give superscripts) with every key title
// literal, and one palette (PlotColour): linetypes 1..7 are its colours in the enum's order, so a
// script that says "lt 2" or "lc 3" gets them; code that names a colour uses gp_colour().
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace meridian::inline report {

/// A gnuplot string literal holding `text` verbatim: single-quoted (gnuplot performs no backslash,
/// backquote or macro substitution inside single quotes), a quote doubled, control characters
/// (newline, carriage return, tab, …) replaced by a space. The only way user text enters a script.
/// Put `noenhanced` after it (or use gp_text), so `_ ^ @ { }` stay literal on the enhanced terminal.
std::string gp_quote(std::string_view text);
/// gp_quote(text) followed by " noenhanced": for `set title|xlabel|ylabel|label` and plot titles,
/// so that "imu_rad_s.txt" keeps its underscores.
std::string gp_text(std::string_view text);

/// The one palette: Okabe & Ito (2008), "Color Universal Design" — distinguishable under the common
/// colour-vision deficiencies and dark enough to read on white. Their yellow (#F0E442) is left out:
/// a line in it vanishes on white. Linetype k (1-based) is the k-th colour of this list.
enum class PlotColour { blue, vermillion, green, purple, orange, sky, black };
/// "rgb '#0072B2'", for `lc` and `fc`.
std::string gp_colour(PlotColour c);
/// The k-th colour (0-based) in the palette's order, cycling.
PlotColour series_colour(std::size_t k);

/// A unit name as printed on a plot: powers as superscripts (m/s^2 → m/s²), sqrt(h) → √h.
std::string unit_label(std::string_view unit);

/// The size of a picture in pixels; the font is the same for every plot.
struct PlotSize {
  int width = 1000, height = 650;
};

/// Margins (`set lmargin|rmargin at screen`) that line up the panels of a multiplot, with room on
/// the right for a key outside the graph.
std::string aligned_panel_margins();

/// A data file written beside the script: `name` is a fixed, plain file name ([A-Za-z0-9_.-]).
struct GnuplotData {
  std::string name, content;
};

/// Runs a gnuplot script that draws to `out_path` (.svg or .png). The runner sets the terminal (svg
/// with `dynamic` and a white background, or pngcairo) at `size` with the house font, the output
/// (a fixed name in the private folder), UTF-8 encoding and the house style (palette, line widths,
/// grid), then appends `script`, which refers to its data files by their plain names. Throws
/// meridian::Error naming `out_path` when gnuplot is missing, fails or draws nothing.
void run_gnuplot(const std::string& out_path, PlotSize size, std::string_view script,
                 const std::vector<GnuplotData>& data = {});

struct PlotSeries {
  std::string title;
  std::vector<double> x, y;
  std::vector<double> y_low, y_high;  ///< optional error bars (same length as y)
  std::string style = "linespoints";  ///< gnuplot style: lines, points, linespoints
  int axis = 1;                       ///< 1 = left y axis, 2 = right y axis
  std::optional<PlotColour> colour;   ///< none: the series' place in the palette
  double line_width = 2.0;
  int dash_type = 1;  ///< gnuplot dashtype 1 (solid) .. 5
};

struct PlotSpec {
  std::string title, xlabel, ylabel, y2label;
  bool logx = false, logy = false;
  std::vector<PlotSeries> series;
  std::vector<std::string> extra;  ///< extra gnuplot commands from the program (never user text)
  PlotSize size{};
};

/// Writes the plot; throws meridian::Error naming the file if gnuplot is missing or fails.
void write_plot(const std::string& path, const PlotSpec& spec);
/// Several plots stacked vertically in one picture (multiplot), their graphs aligned.
void write_plots(const std::string& path, const std::vector<PlotSpec>& panels);

}  // namespace meridian::inline report
