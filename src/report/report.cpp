// The study report: one gnuplot script per figure (kept beside its SVG and PNG so a
// user can re-plot), the pictures of figure 1 copied in, tables 12 and 13 and the
// page, from the analysis step's data/ folder.
//
// The parts, in src/report/: format (numbers and quoting), data (analysis.json and
// the CSV files), gnuplot (the script builder, colours, running gnuplot), figures (the
// table of figures and their drawing functions), tables and page (index.html, with the
// CSS of report.css embedded at build time).
//
// Each script reads its CSV itself (see report/gnuplot.hpp). The C++ side reads the
// CSV too, only to know which curves exist and whether anything is plottable; it never
// alters the numbers.
#include "fragsim/report/report.hpp"

#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "report/data.hpp"
#include "report/figures.hpp"
#include "report/page.hpp"

namespace fragsim {

void write_report(const std::filesystem::path& report_dir, const std::filesystem::path& pictures_dir) {
  using namespace report_detail;
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    throw std::runtime_error(
        "report: gnuplot was not found on PATH; the report's figures need it: install gnuplot-nox "
        "(apt-get install -y gnuplot-nox)");
  }
  const Ctx ctx = read_context(report_dir, pictures_dir);
  const std::vector<Figure> figs = draw_figures(ctx);
  write_text(report_dir / "index.html", page(ctx, figs));
}

}  // namespace fragsim
