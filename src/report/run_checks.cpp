// The run checks: events that reached the time cap (kept in every average, flagged here
// and at the top of the page), the ledger error and the run length.
#include <cmath>
#include <vector>

#include "report/tables.hpp"

namespace fragsim::report_detail {
namespace {

/// "R = 10 cm, η = 0.3" of one grid point.
std::string point_label(const GridPointRow& g) {
  return "R = " + fmt_num(g.R, 4, Style::html) + " cm, η = " + fmt_num(g.eta, 3, Style::html);
}

/// The grid points with capped events.
std::vector<const GridPointRow*> capped_points(const StudyAnalysis& a) {
  std::vector<const GridPointRow*> out;
  for (const GridPointRow& g : a.grid_points) {
    if (num(g.capped) > 0) out.push_back(&g);
  }
  return out;
}

std::string grid_point_table(const std::vector<GridPointRow>& gp) {
  std::string s = "<div><h3>Events per grid point</h3>\n<table>\n" +
                  row({"R (cm)", "η", "events", "capped", "largest ledger error (fraction of E<sub>0</sub>)"}, true);
  for (const GridPointRow& g : gp) {
    std::string r = row({fmt_num(g.R, 4, Style::html), fmt_num(g.eta, 3, Style::html), whole(num(g.events)),
                         whole(num(g.capped)), fmt_num(g.max_rel_error, 2, Style::html)});
    if (num(g.capped) > 0) r.insert(3, " class=\"capped\"");
    s += r;
  }
  return s + "</table>\n</div>\n";
}

std::string run_length_table(const StudyAnalysis& a) {
  std::string s = "<div><h3>Run length per R</h3>\n";
  if (!a.run_length.empty()) {
    s += "<table>\n" + row({"R (cm)", "events", "capped", "median run length (wave crossings, t<sub>sim</sub> c / 2R)",
                            "median steps"},
                           true);
    for (const RunLengthRow& r : a.run_length) {
      s += row({fmt_num(r.R, 4, Style::html), whole(num(r.events)), whole(num(r.capped)),
                fmt_num(r.median_wave_crossings, 3, Style::html), whole(r.median_steps)});
    }
    s += "</table>\n";
  } else {
    s += "<p class=\"note\">Not given in analysis.json.</p>\n";
  }
  return s + "</div>\n";
}

}  // namespace

std::string capped_warning(const StudyAnalysis& a) {
  const auto points = capped_points(a);
  const double calibration = num(a.capped_calibration_events);
  const bool cal = std::isfinite(calibration) && calibration > 0;
  if (points.empty() && !cal) return "";
  double total = 0.0;
  std::string where;
  for (const GridPointRow* g : points) {
    total += num(g->capped);
    where += std::string(where.empty() ? "" : "; ") + point_label(*g) + " (" + whole(num(g->capped)) + " of " +
             whole(num(g->events)) + ")";
  }
  std::string s = "<div class=\"warning\" id=\"capped-warning\"><b>Warning:</b> ";
  if (!points.empty()) {
    s += whole(total) + (total == 1 ? " event" : " events") + " reached the time cap before relaxing, and " +
         (total == 1 ? "is" : "are") + " kept in the averages: " + where + ".";
  }
  if (cal) {
    s += std::string(points.empty() ? "" : " ") + whole(calibration) + " calibration event" +
         (calibration == 1 ? "" : "s") +
         " reached the time cap (E<sub>s</sub> from the "
         "calibration includes " +
         (calibration == 1 ? "it" : "them") + ").";
  }
  return s + " See <a href=\"#run-checks\">Run checks</a>.</div>\n";
}

std::string run_checks(const Ctx& ctx) {
  const StudyAnalysis& a = ctx.A;
  std::string s =
      "<section id=\"run-checks\" class=\"table\">\n<h2>Run checks</h2>\n"
      "<p class=\"sub\">Per grid point: the events, how many of them reached the time cap (MODEL.md "
      "section 7; they are kept in every average and flagged here), and the largest ledger error, "
      "max |E<sub>0</sub> − ledger terms| / E<sub>0</sub> over each run.</p>\n";
  if (a.grid_points.empty()) {
    return s +
           "<p class=\"note\">Not given in analysis.json (an analysis of an older fragsim): run fragsim analyze "
           "again.</p>\n</section>\n";
  }
  const double total = num(a.capped_events);
  if (capped_points(a).empty())
    s += "<p>No grid event reached the time cap.</p>\n";
  else
    s += "<p class=\"note\">" + whole(total) + (total == 1 ? " grid event" : " grid events") +
         " reached the time cap (rows marked).</p>\n";
  s += "<div class=\"tables\">\n" + grid_point_table(a.grid_points) + run_length_table(a);
  return s + "</div>\n</section>\n";
}

}  // namespace fragsim::report_detail
