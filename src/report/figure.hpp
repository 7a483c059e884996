#pragma once
// One figure of the report as the page shows it: drawn (with its files), skipped or
// failed (with the reason), its caption and notes.
#include <string>
#include <vector>

namespace fragsim::report_detail {

struct Figure {
  int number = 0;
  std::string name;                ///< file stem, e.g. fig05_epsR_by_R
  std::string title;               ///< short heading (HTML)
  std::string caption;             ///< what is plotted (HTML)
  std::vector<std::string> notes;  ///< HTML remarks: missing fits, ...
  enum class Status { drawn, skipped, failed } status = Status::skipped;
  std::string reason;   ///< why skipped or failed (HTML)
  bool has_csv = true;  ///< figure 1 has pictures instead
  std::string image;    ///< PNG shown on the page
  std::string vector;   ///< SVG linked from the page
  struct Picture {
    std::string label, image, link;  ///< figure 1: caption, PNG (or SVG) shown, file linked
  };
  std::vector<Picture> pictures;
};

/// The figure's CSV, relative to the report folder.
inline std::string csv_rel(const Figure& f) { return "data/" + f.name + ".csv"; }

}  // namespace fragsim::report_detail
