#include "report/page.hpp"

#include <cmath>
#include <sstream>
#include <string_view>

#include "report/gnuplot.hpp"
#include "report/tables.hpp"

namespace fragsim::report_detail {
namespace {

// kReportCss: the bytes of src/report/report.css, NUL-terminated, written into the
// build tree by cmake/embed_text.cmake (regenerated when report.css changes).
#include "report_css.inc"

constexpr std::string_view kCss(kReportCss, sizeof kReportCss - 1);

// ---------------------------------------------------------------- figures

/// Figure 1 drawn: its pictures side by side, each linked to its SVG.
std::string pictures_html(const Figure& f, const std::string& head) {
  std::string s = "<div class=\"pics\">\n";
  for (const auto& p : f.pictures) {
    s += "<figure><a href=\"" + escape_markup(p.link) + "\"><img src=\"" + escape_markup(p.image) +
         "\" alt=\"final state, " + p.label + "\"></a><figcaption>" + p.label + "</figcaption></figure>\n";
  }
  return s + "</div>\n<figcaption>" + head + f.caption + "</figcaption>\n";
}

/// A figure drawn by gnuplot: the PNG linked to its SVG, the caption, the notes and the files.
std::string plot_html(const Figure& f, const std::string& head) {
  std::string s = "<a href=\"" + f.vector + "\"><img src=\"" + f.image + "\" width=\"" + std::to_string(kWidthPx) +
                  "\" height=\"" + std::to_string(kHeightPx) + "\" alt=\"Figure " + std::to_string(f.number) +
                  "\"></a>\n";
  s += "<figcaption>" + head + f.caption;
  for (const auto& n : f.notes) s += " <span class=\"note\">" + n + "</span>";
  s += "<span class=\"links\"><a href=\"" + f.vector + "\">SVG</a><a href=\"" + f.image + "\">PNG</a><a href=\"" +
       csv_rel(f) + "\">data (CSV)</a><a href=\"" + f.name + ".gp\">gnuplot script</a></span></figcaption>\n";
  return s;
}

/// A figure skipped or failed: a placeholder with the reason, and what it would show.
std::string placeholder_html(const Figure& f, const std::string& head) {
  const char* what = f.status == Figure::Status::failed ? "failed" : "skipped";
  std::string s = "<div class=\"placeholder\"><p><b>Figure " + std::to_string(f.number) + " " + what + ":</b> " +
                  f.reason + "</p></div>\n";
  s += "<figcaption>" + head + "Would show: " + f.caption;
  if (f.has_csv && f.status == Figure::Status::failed) {
    s += "<span class=\"links\"><a href=\"" + csv_rel(f) + "\">data (CSV)</a><a href=\"" + f.name +
         ".gp\">gnuplot script</a></span>";
  }
  return s + "</figcaption>\n";
}

std::string figure_html(const Figure& f) {
  const std::string id = "fig" + num_str(f.number);
  std::string s = "<figure id=\"" + id + "\" class=\"fig" + std::string(f.number == 1 ? " wide" : "") +
                  (f.status != Figure::Status::drawn ? " skipped" : "") + "\">\n";
  const std::string head = "<b>Figure " + std::to_string(f.number) + ". " + f.title + ".</b> ";
  if (f.status == Figure::Status::drawn && f.number == 1) {
    s += pictures_html(f, head);
  } else if (f.status == Figure::Status::drawn) {
    s += plot_html(f, head);
  } else {
    s += placeholder_html(f, head);
  }
  return s + "</figure>\n";
}

void figures_section(std::ostringstream& s, const std::vector<Figure>& figs) {
  s << "<section id=\"figures\">\n<h2>Figures</h2>\n";
  std::vector<std::string> missing;
  for (const auto& f : figs) {
    if (f.status != Figure::Status::drawn) {
      missing.push_back("<a href=\"#fig" + num_str(f.number) + "\">Figure " + std::to_string(f.number) + "</a> " +
                        (f.status == Figure::Status::failed ? "failed" : "skipped"));
    }
  }
  if (!missing.empty()) {
    s << "<div class=\"notice\">Not drawn:<ul>\n";
    for (const auto& m : missing) s << "<li>" << m << "</li>\n";
    s << "</ul></div>\n";
  }
  s << "<p class=\"sub\">Each figure links to its SVG, its data (CSV, in <code>data/</code>) and the gnuplot script "
       "that draws it (<code>gnuplot figNN_name.gp</code> in this folder re-plots it).</p>\n";
  s << "<div class=\"grid\">\n";
  for (const auto& f : figs) s << figure_html(f);
  s << "</div>\n</section>\n";
}

// ---------------------------------------------------------------- provenance

void cpu_time(std::ostringstream& s, double cpu) {
  s << "<dt>total CPU time</dt><dd>";
  if (std::isfinite(cpu)) {
    s << fmt_num(cpu, 4, Style::html) << " s";
    if (cpu >= 3600.0) {
      s << " (" << fixed(cpu / 3600.0, 2) << " h)";
    } else if (cpu >= 60.0) {
      s << " (" << fixed(cpu / 60.0, 1) << " min)";
    }
  } else {
    s << "—";
  }
  s << "</dd>\n";
}

void provenance_section(std::ostringstream& s, const StudyAnalysis& a, const std::string& name) {
  s << "<section id=\"provenance\">\n<h2>Provenance</h2>\n<dl class=\"kv\">\n";
  s << "<dt>study</dt><dd>" << escape_markup(name) << "</dd>\n"
    << "<dt>code version</dt><dd><code>" << (a.code_version.empty() ? "—" : escape_markup(a.code_version))
    << "</code></dd>\n";
  s << "<dt>events</dt><dd>" << (a.events ? std::to_string(*a.events) : "—") << "</dd>\n";
  cpu_time(s, a.cpu_seconds);
  if (!a.radii.empty()) s << "<dt>radii R (cm)</dt><dd>" << json_html(json(a.radii)) << "</dd>\n";
  s << "</dl>\n<details open>\n<summary>Configuration</summary>\n<pre>";
  s << escape_markup(a.configuration);
  s << "</pre>\n</details>\n</section>\n";
}

}  // namespace

std::string page(const Ctx& ctx, const std::vector<Figure>& figs) {
  const StudyAnalysis& a = ctx.A;
  const std::string name = a.study.empty() ? "unnamed study" : a.study;
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>fragsim report: " << escape_markup(name) << "</title>\n<style>\n"
    << kCss << "</style>\n</head>\n<body>\n<main>\n"
    << "<header>\n<h1>fragsim report: " << escape_markup(name) << "</h1>\n"
    << "<p>From damage to fragmentation: collisions of two brittle discs at many impact energies, sizes and "
       "disorder realisations (STUDY.md).</p>\n</header>\n"
    << capped_warning(a) << at_a_glance(ctx);
  provenance_section(s, a, name);
  s << "<section id=\"windows\">\n<h2>Fit windows</h2>\n<p class=\"sub\">Documented defaults, the same for every "
       "study (STUDY.md section 4).</p>\n"
    << kv_table(&ctx.A.windows) << "</section>\n";
  figures_section(s, figs);
  s << table12(ctx) << table13(ctx) << finite_size_tables(ctx) << critical_tables(ctx) << refinement_table(ctx) << variants_table(ctx) << largest_fragments_table(ctx)
    << run_checks(ctx);
  s << "<footer>Written by fragsim's report generator from <code>data/analysis.json</code> and the CSV files in "
       "<code>data/</code>.</footer>\n</main>\n</body>\n</html>\n";
  return s.str();
}

}  // namespace fragsim::report_detail
