#pragma once
// The parts the figures share: the frame of a CSV figure (load, check, build the script,
// run gnuplot), the curve of a mean against eta, the eta_c mark, the fit lines and their
// keys, and common axis settings.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "report/data.hpp"
#include "report/figure.hpp"
#include "report/gnuplot.hpp"

namespace fragsim::report_detail {

/// Log-log axes labelled by powers of ten.
inline constexpr char kLogLogAxes[] = "set logscale xy\nset format x \"10^{%L}\"\nset format y \"10^{%L}\"\n";

/// Loads data/<name>.csv and checks it has rows and the columns; otherwise marks
/// the figure skipped and returns nullopt.
std::optional<Csv> load(const Ctx& ctx, Figure& f, const std::vector<std::string>& needed);

/// The frame of a figure drawn from its CSV: loads it with the `needed` columns (or
/// skips the figure), lets `build(script, csv)` fill the script and runs gnuplot.
/// `build` returns false, after setting f.reason, when there is nothing to draw.
template <class Build>
void plot_csv(const Ctx& ctx, Figure& f, const std::vector<std::string>& needed, Build build) {
  const auto c = load(ctx, f, needed);
  if (!c) return;
  Script s(csv_rel(f));
  if (!build(s, *c)) return;
  run_gnuplot(ctx, f, s, *c);
}

/// `pt <point_type(i)> ps <size> lc rgb "<color>"`: the points of the i-th curve.
std::string point_style(std::size_t i, const char* size, const std::string& color);

/// "mean ± se against eta" for one curve: yerrorlines when there is an se column.
std::string mean_item(Script& s, int x, int y, int se, const std::string& filter, int extra, const std::string& style,
                      const std::string& title);

/// The settings of a non-negative mean against eta: labels, the key top right, `headroom`
/// (a fraction of the graph) above the curves for the key, and the title.
void eta_axes(Script& s, const std::string& ylabel, const char* headroom, const std::string& title);

/// The vertical line and error band of eta_c, named in the key (call after the data items).
void mark_etac(Script& s, const std::optional<ValErr>& etac, const std::string& label, int id);

/// The caption's sentence on the eta_c mark; `how` names the estimate. One that is not measured is not
/// marked, and the caption says why.
std::string etac_caption(const Reading& etac, const char* how);

/// The definition of `fn(x) = exp(log_amplitude) * x**(exponent)` on [lo, hi], NaN outside.
std::string power_law(const std::string& fn, double lo, double hi, const std::string& log_amplitude,
                      const std::string& exponent);

/// The key of a fit line: `prefix` and the fitted value ± error, with its number of points n when finite.
std::string fit_key(const std::string& prefix, const ValErr& v, double n);

/// The figure's note when the fit of `what` is not a measurement (fragsim/base/measurement.hpp): why, and that no
/// line is drawn.
std::string fit_note_missing(const char* what, const Reading& r);

/// A label inside the graph saying that no fit is drawn.
void label_no_fit(Script& s, const std::string& text);

}  // namespace fragsim::report_detail
