#include "report/figure_parts.hpp"

#include <cmath>

namespace fragsim::report_detail {

std::optional<Csv> load(const Ctx& ctx, Figure& f, const std::vector<std::string>& needed) {
  const std::string rel = "data/" + f.name + ".csv";
  Csv c = read_csv(ctx.dir / rel);
  if (!c.exists) {
    f.reason = "<code>" + rel + "</code> is missing.";
    return std::nullopt;
  }
  if (c.rows.empty()) {
    f.reason = "<code>" + rel + "</code> has no rows.";
    return std::nullopt;
  }
  for (const auto& n : needed) {
    if (c.col(n) == 0) {
      f.reason = "<code>" + rel + "</code> has no column <code>" + escape_markup(n) + "</code>.";
      return std::nullopt;
    }
  }
  return c;
}

std::string point_style(std::size_t i, const char* size, const std::string& color) {
  return "pt " + std::to_string(point_type(i)) + " ps " + size + " lc rgb \"" + color + "\"";
}

std::string mean_item(Script& s, int x, int y, int se, const std::string& filter, int extra, const std::string& style,
                      const std::string& title) {
  std::vector<int> cols{x, y};
  if (se) cols.push_back(se);
  if (extra) cols.push_back(extra);
  const std::string b = s.block(cols, filter);
  return b + (se ? " using 1:2:3 with yerrorlines " : " using 1:2 with linespoints ") + style + " title " +
         gp_quote(title);
}

void eta_axes(Script& s, const std::string& ylabel, const char* headroom, const std::string& title) {
  s.settings << "set xlabel \"η\"\nset ylabel " << gp_quote(ylabel) << "\nset key top right\n"
             << "set autoscale xfix\nset offsets graph 0.03, graph 0.03, graph " << headroom
             << ", 0   # margins; headroom for the key\n"
             << "set yrange [0:*]   # a non-negative quantity\n"
             << "set title " << gp_quote(title) << "\n";
}

void mark_etac(Script& s, const std::optional<ValErr>& etac, const std::string& label, int id) {
  if (!etac) return;
  const double v = etac->value;
  const double e = etac->error;
  if (std::isfinite(e) && e > 0.0) {
    s.settings << "set object " << id << " rect from " << g17(v - e) << ", graph 0 to " << g17(v + e)
               << ", graph 1 behind fillcolor rgb \"#f4a582\" fillstyle solid 0.30 noborder\n";
  }
  s.settings << "set arrow " << id << " from " << g17(v) << ", graph 0 to " << g17(v)
             << ", graph 1 nohead dt 2 lw 1.5 lc rgb \"" << kMarkColor << "\" front\n";
  // Named in the key, not by a label beside the line: a label would cross the curves near their peak.
  s.items.push_back(
      "NaN with lines dt 2 lw 1.5 lc rgb \"" + std::string(kMarkColor) + "\" title " +
      gp_quote(label + " = " + fmt_pm(v, e, Style::gnuplot) + (std::isfinite(e) && e > 0.0 ? " (band: ± error)" : "")));
}

std::string etac_caption(const Reading& etac, const char* how) {
  if (!etac.measured)
    return " η<sub>c</sub> (" + std::string(how) + ") is " + not_measured_html(etac) + "; so it is not marked.";
  return " Dashed line and shaded band: η<sub>c</sub> = " + fmt_pm(etac.value, etac.error, Style::html) + " (" + how +
         ", bootstrap error).";
}

std::string power_law(const std::string& fn, double lo, double hi, const std::string& log_amplitude,
                      const std::string& exponent) {
  return fn + "(x) = (x >= " + g17(lo) + " && x <= " + g17(hi) + ") ? exp(" + log_amplitude + ") * x**(" + exponent +
         ") : NaN\n";
}

std::string fit_key(const std::string& prefix, const ValErr& v, double n) {
  return gp_quote(prefix + fmt_pm(v.value, v.error, Style::gnuplot) +
                  (std::isfinite(n) ? " (n = " + fmt_num(n, 6, Style::gnuplot) + ")" : ""));
}

std::string fit_note_missing(const char* what, const Reading& r) {
  return std::string(what) + " is " + not_measured_html(r) + "; so no fit line is drawn.";
}

void label_no_fit(Script& s, const std::string& text) {
  s.settings << "set label 20 " << gp_quote(text)
             << " at graph 0.5, graph 0.92 center front textcolor rgb \"#8a4b00\"\n";
}

}  // namespace fragsim::report_detail
