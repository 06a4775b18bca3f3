#pragma once
// Figures of the analyses, drawn by gnuplot run as an external program: the data travel
// inline in a script written beside the figure, so a figure can be restyled and redrawn
// without rerunning the analysis (`gnuplot sweep.gp`).
#include <string>
#include <vector>

namespace ffr {

enum class SeriesStyle {
  band,    ///< a line through the means with a shaded mean ± SEM band
  points,  ///< markers with error bars (x error bars too when x_err is given)
  bars,    ///< one bar per category with an error bar; categories side by side
};

struct PlotSeries {
  std::string title;
  SeriesStyle style = SeriesStyle::band;
  std::vector<double> x, y, y_err;
  std::vector<double> x_err;  ///< points only; empty for none
  int colour = 0;             ///< index into a fixed palette
};

/// A horizontal line across the plot: a reference value such as the planner's.
struct ReferenceLine {
  std::string title;
  double y = 0;
  int colour = 0;
  int dash = 2;  ///< gnuplot dash type: 2 dashed, 3 dotted, 4 dash-dot
};

struct PlotSpec {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<ReferenceLine> references;
  /// Bar plots: the label of category c, whose bars sit at x = c (series x must be 0, 1, ...).
  std::vector<std::string> categories;
  bool y_from_zero = false;  ///< start the y axis at 0 (percentages)
};

enum class PlotStatus { written, gnuplot_missing, gnuplot_failed };

/// Writes `stem`.gp, then `stem`.png and `stem`.svg by running `gnuplot stem.gp` (found on
/// PATH); each figure appears atomically. Returns gnuplot_missing when there is no gnuplot
/// and gnuplot_failed when it exits with an error; the script is written in both cases.
PlotStatus write_plot(const PlotSpec& plot, const std::string& stem);

/// "1 seed", "3 seeds": counts in titles.
std::string count_of(std::size_t n, const std::string& noun);

/// "written", "skipped: gnuplot not found on PATH" or "failed: gnuplot reported an error".
std::string to_string(PlotStatus status);

}  // namespace ffr
