#include "analysis/plot.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <sstream>

#include "core/error.hpp"
#include "core/file_io.hpp"

extern char** environ;

namespace ffr {
namespace {

namespace fs = std::filesystem;

// Colour-blind-safe (Okabe-Ito).
constexpr const char* kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"};

std::string colour(int index) {
  constexpr int n = static_cast<int>(std::size(kPalette));
  return kPalette[((index % n) + n) % n];
}

/// A gnuplot single-quoted string: only the quote itself needs escaping (as '').
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

double at(const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : 0.0; }

std::string number(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

struct Range {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool degenerate() const { return hi - lo < 1e-9; }
};

/// The axis ranges gnuplot cannot choose itself: one where all data sit on one value (it
/// would warn and widen it arbitrarily), and a y axis that starts at 0.
std::string ranges(const PlotSpec& p) {
  Range x, y;
  for (const PlotSeries& s : p.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      x.add(s.x[i] - at(s.x_err, i));
      x.add(s.x[i] + at(s.x_err, i));
      y.add(s.y[i] - at(s.y_err, i));
      y.add(s.y[i] + at(s.y_err, i));
    }
  }
  for (const ReferenceLine& r : p.references) y.add(r.y);
  std::ostringstream out;
  out.precision(10);
  if (p.categories.empty() && x.lo <= x.hi && x.degenerate()) out << "set xrange [" << x.lo - 1 << ':' << x.hi + 1 << "]\n";
  if (y.lo > y.hi) return out.str();
  if (p.y_from_zero) {
    out << "set yrange [0:" << (y.hi > 0 ? 1.08 * y.hi : 1.0) << "]\n";
  } else if (y.degenerate()) {
    out << "set yrange [" << y.lo - 1 << ':' << y.hi + 1 << "]\n";
  }
  return out.str();
}

/// Bars of series s among `count` bar series: centred side by side around each category.
double bar_offset(int s, int count, double width) { return (s - (count - 1) / 2.0) * width; }

/// The figure files' names are variables with defaults beside the script, so that the
/// script redraws the figures when run from its folder and ffr can direct them elsewhere.
std::string script(const PlotSpec& p, const std::string& png, const std::string& svg) {
  std::ostringstream out;
  out.precision(10);
  out << "# Written by ffr; redraw from this folder with: gnuplot <this file>\n"
      << "if (!exists(\"png_file\")) png_file = " << quoted(png) << "\n"
      << "if (!exists(\"svg_file\")) svg_file = " << quoted(svg) << "\n"
      << "set encoding utf8\nset termoption noenhanced\n"
      << "set title " << quoted(p.title) << "\nset xlabel " << quoted(p.x_label) << "\nset ylabel "
      << quoted(p.y_label) << "\n"
      << "set grid\nset key above box\n" << ranges(p);
  int bar_count = 0;
  for (const PlotSeries& s : p.series) bar_count += s.style == SeriesStyle::bars ? 1 : 0;
  const double bar_width = bar_count > 0 ? 0.8 / bar_count : 0;
  if (p.categories.empty()) {
    out << "set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\n";
  } else {
    out << "set xrange [-0.6:" << static_cast<double>(p.categories.size()) - 0.4 << "]\nset xtics (";
    for (std::size_t c = 0; c < p.categories.size(); ++c) out << (c ? ", " : "") << quoted(p.categories[c]) << ' ' << c;
    out << ")\nset boxwidth " << bar_width << " absolute\nset style fill solid 0.7 border -1\n";
  }
  for (std::size_t s = 0; s < p.series.size(); ++s) {
    const PlotSeries& series = p.series[s];
    out << "$series" << s << " << EOD\n";
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      out << series.x[i] << ' ' << series.y[i] << ' ' << at(series.y_err, i) << ' ' << at(series.x_err, i) << '\n';
    }
    out << "EOD\n";
  }
  std::vector<std::string> items;
  int bar_index = 0;
  for (std::size_t s = 0; s < p.series.size(); ++s) {
    const PlotSeries& series = p.series[s];
    const std::string data = "$series" + std::to_string(s), rgb = " lc rgb " + quoted(colour(series.colour));
    switch (series.style) {
      case SeriesStyle::band:
        items.push_back(data + " using 1:($2-$3):($2+$3) with filledcurves fc rgb " + quoted(colour(series.colour)) +
                        " fs transparent solid 0.2 noborder notitle");
        items.push_back(data + " using 1:2 with linespoints" + rgb + " lw 2 pt 7 ps 0.8 title " +
                        quoted(series.title + " (mean ± SEM)"));
        break;
      case SeriesStyle::points:
        items.push_back(data + (series.x_err.empty() ? " using 1:2:3 with yerrorbars" : " using 1:2:4:3 with xyerrorbars") +
                        rgb + " lw 2 pt 9 ps 1.6 title " + quoted(series.title + " (mean ± SEM)"));
        break;
      case SeriesStyle::bars:
        items.push_back(data + " using ($1+" + number(bar_offset(bar_index++, bar_count, bar_width)) +
                        "):2:3 with boxerrorbars" + rgb + " title " + quoted(series.title + " (mean ± SEM)"));
        break;
    }
  }
  for (const ReferenceLine& r : p.references) {
    items.push_back(number(r.y) + " with lines lc rgb " + quoted(colour(r.colour)) + " lw 2 dt " +
                    std::to_string(r.dash) + " title " + quoted(r.title));
  }
  out << "set terminal pngcairo size 1000,620 font 'sans,11'\nset output png_file\nplot ";
  for (std::size_t i = 0; i < items.size(); ++i) out << (i ? ", \\\n     " : "") << items[i];
  out << "\nset terminal svg size 1000,620 font 'sans,11' background rgb 'white'\nset output svg_file\nreplot\n"
      << "set output\n";
  return out.str();
}

/// Runs `gnuplot -e <definitions> script` without a shell (nothing in the paths is
/// interpreted); -1 when there is no gnuplot, else its exit status.
int run_gnuplot(const std::string& definitions, const std::string& script_path) {
  std::string program = "gnuplot", flag = "-e", defs = definitions, argument = script_path;
  char* argv[] = {program.data(), flag.data(), defs.data(), argument.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", nullptr, nullptr, argv, environ);
  if (spawned == ENOENT) return -1;
  if (spawned != 0) throw Error("cannot start gnuplot: " + std::string(std::strerror(spawned)));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error("lost track of gnuplot: " + std::string(std::strerror(errno)));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

}  // namespace

PlotStatus write_plot(const PlotSpec& plot, const std::string& stem) {
  // gnuplot writes into temporary names; the figures are renamed into place only when it
  // succeeded, so a reader never sees a half-drawn figure.
  const std::string png = stem + ".png", svg = stem + ".svg", png_tmp = png + ".tmp", svg_tmp = svg + ".tmp";
  const auto name = [](const std::string& path) { return fs::path(path).filename().string(); };
  write_file_atomic(stem + ".gp", script(plot, name(png), name(svg)));
  const int status = run_gnuplot("png_file = " + quoted(png_tmp) + "; svg_file = " + quoted(svg_tmp), stem + ".gp");
  if (status != 0) {
    std::error_code ignored;
    fs::remove(png_tmp, ignored);
    fs::remove(svg_tmp, ignored);
    return status < 0 ? PlotStatus::gnuplot_missing : PlotStatus::gnuplot_failed;
  }
  fs::rename(png_tmp, png);
  fs::rename(svg_tmp, svg);
  return PlotStatus::written;
}

std::string count_of(std::size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string to_string(PlotStatus status) {
  switch (status) {
    case PlotStatus::written: return "written";
    case PlotStatus::gnuplot_missing: return "skipped: gnuplot not found on PATH (install gnuplot-nox)";
    case PlotStatus::gnuplot_failed: return "failed: gnuplot reported an error";
  }
  return "unknown";
}

}  // namespace ffr
