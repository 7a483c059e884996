#pragma once
// gnuplot: the script of one figure, built from datablocks, settings and plot items;
// the colours and point types of the curves; running gnuplot on a script.
//
// Each script reads its CSV itself: rows are picked into datablocks with
// `plot ... with table if (...)` (gnuplot 5.4), one datablock per curve, so the
// CSV may list the curves' rows in any interleaving.
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "report/data.hpp"
#include "report/figure.hpp"

namespace fragsim::report_detail {

inline constexpr int kWidthPx = 900;  // PNG and SVG size (unit: px)
inline constexpr int kHeightPx = 600;

inline constexpr char kMarkColor[] = "#b2182b";  // eta_c and fit lines
inline constexpr char kFitColor[] = "#d6604d";

/// Curve colours: viridis from dark violet to green (the bright yellow end is
/// hard to see on white), for curves ordered by R or eta.
std::string seq_color(std::size_t i, std::size_t n);

/// The colour a fraction t of the way from a to b (RGB, 0..255).
std::string mix(const double a[3], const double b[3], double t);

/// Filled point types (square, circle, triangle, inverted triangle, diamond).
int point_type(std::size_t i);

/// A gnuplot script under construction.
class Script {
 public:
  explicit Script(std::string csv) : csv_(std::move(csv)) {}

  /// A datablock of the CSV's columns `cols` (1-based), of the rows where `filter`
  /// (a gnuplot expression; empty: all rows) holds. The filter's columns must be
  /// among `cols`: gnuplot evaluates `if` only on the columns the `using` reads.
  std::string block(const std::vector<int>& cols, const std::string& filter = {});

  std::ostringstream settings;
  std::vector<std::string> items;

  /// The whole script: header comments, the datablocks, the common and the figure's
  /// settings, the plot for the SVG and a replot for the PNG.
  std::string text(const Figure& f, const Csv& csv) const;

 private:
  std::string csv_;
  std::string tables_;
  int blocks_ = 0;
};

/// A gnuplot condition: column c equals v (to a relative 1e-9).
std::string eq_filter(int c, double v);

/// Labelled tics at 1, 2, 5 x 10^k (more for narrower spans) for a log axis spanning less than two decades
/// (gnuplot labels only the powers of ten, which may leave one or two labels).
std::string log_tics(const char* axis, double lo, double hi);

/// A log axis over the data's span [lo, hi] widened by the factors `below` and `above` (> 1): its range,
/// and log_tics of that range, so that the labels are as dense as the plotted span allows (gnuplot's own
/// range would widen to whole decades and crowd them). Empty for a span that is not positive.
std::string log_axis(const char* axis, double lo, double hi, double below, double above);

/// Writes the script, runs gnuplot in the report folder and checks its exit status
/// and both outputs.
void run_gnuplot(const Ctx& ctx, Figure& f, const Script& script, const Csv& csv);

}  // namespace fragsim::report_detail
