#pragma once
// Plots through gnuplot (Debian gnuplot-nox): SVG or PNG chosen by the output file's extension.
//
// Every plot goes through run_gnuplot(), the one place that launches gnuplot: it is spawned with an
// argument vector (never a shell), inside a private temporary folder (mkdtemp) where the script, the
// data and the picture have fixed names, so no path is ever pasted into gnuplot source. The picture
// is then written into place atomically; a failed plot leaves nothing behind. Text from the user
// (titles built from file names) enters a script only through gp_quote().
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace meridian::inline report {

/// A gnuplot string literal holding `text` verbatim: single-quoted (gnuplot performs no backslash,
/// backquote or macro substitution inside single quotes), a quote doubled, control characters
/// (newline, carriage return, tab, …) replaced by a space. The only way user text enters a script.
/// Put `noenhanced` after it where the terminal is enhanced, so `_ ^ @ { }` stay literal.
std::string gp_quote(std::string_view text);

/// A data file written beside the script: `name` is a fixed, plain file name ([A-Za-z0-9_.-]).
struct GnuplotData {
  std::string name, content;
};

/// Runs a gnuplot script that draws to `out_path` (.svg or .png). `terminal_options` follow the
/// terminal name (e.g. "size 900,600 enhanced font 'sans,11'"); the runner sets the
/// terminal (svg, adding `dynamic` and a white background, or pngcairo), the output (a fixed name in the private folder) and UTF-8 encoding, then appends
/// `script`, which refers to its data files by their plain names. Throws meridian::Error naming
/// `out_path` when gnuplot is missing, fails or draws nothing.
void run_gnuplot(const std::string& out_path, std::string_view terminal_options, std::string_view script,
                 const std::vector<GnuplotData>& data = {});

struct PlotSeries {
  std::string title;
  std::vector<double> x, y;
  std::vector<double> y_low, y_high;  ///< optional error bars (same length as y)
  std::string style = "linespoints";  ///< gnuplot style: lines, points, linespoints
  int axis = 1;                       ///< 1 = left y axis, 2 = right y axis
};

struct PlotSpec {
  std::string title, xlabel, ylabel, y2label;
  bool logx = false, logy = false;
  std::vector<PlotSeries> series;
  std::vector<std::string> extra;  ///< extra gnuplot commands from the program (never user text)
  int width = 900, height = 600;
};

/// Writes the plot; throws meridian::Error naming the file if gnuplot is missing or fails.
void write_plot(const std::string& path, const PlotSpec& spec);
/// Several plots stacked vertically in one picture (multiplot).
void write_plots(const std::string& path, const std::vector<PlotSpec>& panels);

}  // namespace meridian::inline report
