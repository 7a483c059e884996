#pragma once
// The study report (STUDY.md section 6): figures drawn with gnuplot from the
// analysis step's CSV files, the two tables, and a static index.html.
//
// Input, written by the analysis step:
//   report_dir/data/figNN_name.csv   one per figure 2..11 (header line, commas)
//   report_dir/data/analysis.json    provenance, fits, windows, tables' values
//   pictures_dir/final_R<R>_eta<eta>.png|svg   the final-state pictures (figure 1)
// Output, in report_dir:
//   figNN_name.gp   the gnuplot script of each figure (reads data/figNN_name.csv;
//                   re-plot with `cd report_dir && gnuplot figNN_name.gp`)
//   figNN_name.svg, figNN_name.png
//   fig01_final_eta<eta>.png|svg    copies of the pictures of one R
//   index.html      self-contained page (inline CSS, relative links only)
// A missing or empty CSV skips its figure with a note on the page; a fit given
// as null is drawn without its line and the figure says so.
#include <filesystem>
#include <string>

#include "fragsim/analysis/study_analysis.hpp"

namespace fragsim {

/// Writes the report described above. Throws std::runtime_error when gnuplot is
/// not on PATH (the message says "install gnuplot-nox"), when
/// data/analysis.json is missing or unreadable, or when a file cannot be written.
/// A figure whose gnuplot run fails is reported as failed on the page (with
/// gnuplot's message, also kept in figNN_name.log) and on std::cerr; the other
/// figures are still drawn.
void write_report(const std::filesystem::path& report_dir, const std::filesystem::path& pictures_dir);

/// The main results of an analysis as lines of text, as `fragsim study` and `fragsim analyze` print
/// them: the energy scale, the damage threshold per R, eta_c per R and the collapse (several radii),
/// and at the largest R eta_c by both estimators and beta, gamma, tau, each with the bias that the
/// same analysis has on its percolation twin when the twin was measured. An estimate that is not a
/// measurement reads "not measured (why)" (fragsim/base/measurement.hpp).
std::string analysis_summary(const StudyAnalysis& A);

}  // namespace fragsim
