// Figure 1: the final-state pictures of the study (pictures/final_R<R>_eta<eta>.png|svg)
// of one R, copied into the report as fig01_final_eta<eta>.png|svg.
#include <cmath>
#include <cstdlib>
#include <map>
#include <regex>
#include <string>
#include <system_error>

#include "report/figures.hpp"

namespace fragsim::report_detail {
namespace {

struct Pic {
  double eta;
  std::string R_text, eta_text;  // as in the file name
  bool png = false, svg = false;
};

using PicsByR = std::map<double, std::map<double, Pic>>;  // R -> eta -> files

/// Removes the copies of an earlier report: the pictures of another R must not remain.
void remove_old_copies(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("fig01_final_", 0) == 0) fs::remove(e.path(), ec);
  }
}

/// The pictures of the folder, by R and eta.
PicsByR scan_pictures(const fs::path& pictures_dir) {
  PicsByR by_R;
  std::error_code ec;
  const std::regex re(R"(final_R([0-9.eE+-]+)_eta([0-9.eE+-]+)\.(png|svg))");
  for (const auto& e : fs::directory_iterator(pictures_dir, ec)) {
    const std::string n = e.path().filename().string();
    std::smatch m;
    if (!std::regex_match(n, m, re)) continue;
    char* end1 = nullptr;
    char* end2 = nullptr;
    const std::string rs = m[1].str(), es = m[2].str();
    const double R = std::strtod(rs.c_str(), &end1);
    const double eta = std::strtod(es.c_str(), &end2);
    if (*end1 != '\0' || *end2 != '\0' || !std::isfinite(R) || !std::isfinite(eta)) continue;
    Pic& p = by_R[R][eta];
    p.eta = eta;
    p.eta_text = es;
    p.R_text = rs;
    (m[3].str() == "png" ? p.png : p.svg) = true;
  }
  return by_R;
}

/// Copies the pictures of one R into the report and lists them in the figure; returns
/// their etas as page text.
std::string copy_pictures(const Ctx& ctx, Figure& f, const std::map<double, Pic>& pics) {
  std::string etas;
  for (const auto& [eta, p] : pics) {
    const std::string stem = "fig01_final_eta" + p.eta_text;
    const std::string src = "final_R" + p.R_text + "_eta" + p.eta_text;
    if (p.png)
      fs::copy_file(ctx.pictures_dir / (src + ".png"), ctx.dir / (stem + ".png"), fs::copy_options::overwrite_existing);
    if (p.svg)
      fs::copy_file(ctx.pictures_dir / (src + ".svg"), ctx.dir / (stem + ".svg"), fs::copy_options::overwrite_existing);
    f.pictures.push_back(
        {"η = " + escape_markup(p.eta_text), stem + (p.png ? ".png" : ".svg"), stem + (p.svg ? ".svg" : ".png")});
    etas += (etas.empty() ? "" : ", ") + escape_markup(p.eta_text);
  }
  return etas;
}

}  // namespace

void draw_final_states(const Ctx& ctx, Figure& f) {
  f.has_csv = false;
  f.caption =
      "Final states of collisions at several η: polygons coloured by fragment, intact beams drawn as lines between "
      "centroids, broken beams absent. Each picture links to its SVG when there is one.";
  remove_old_copies(ctx.dir);
  const fs::path& pictures_dir = ctx.pictures_dir;
  if (pictures_dir.empty() || !fs::is_directory(pictures_dir)) {
    f.reason = "no pictures folder (<code>" + escape_markup(pictures_dir.string()) + "</code>).";
    return;
  }
  const PicsByR by_R = scan_pictures(pictures_dir);
  if (by_R.empty()) {
    f.reason = "no pictures <code>final_R&lt;R&gt;_eta&lt;eta&gt;.png</code> in <code>" +
               escape_markup(pictures_dir.string()) + "</code>.";
    return;
  }
  // The R with the most pictures; of equal counts the largest.
  auto best = by_R.begin();
  for (auto it = by_R.begin(); it != by_R.end(); ++it) {
    if (it->second.size() >= best->second.size()) best = it;
  }
  const double R = best->first;
  const std::string etas = copy_pictures(ctx, f, best->second);
  f.caption = "Final states of " + std::to_string(best->second.size()) +
              " collisions at R = " + fmt_num(R, 4, Style::html) + " cm for η = " + etas +
              ": polygons coloured by fragment, intact beams drawn as lines between centroids, broken beams absent. "
              "Each picture links to its SVG when there is one.";
  f.status = Figure::Status::drawn;
}

}  // namespace fragsim::report_detail
