#include "report/gnuplot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <system_error>

namespace fragsim::report_detail {

// ---------------------------------------------------------------- colours and points

std::string seq_color(std::size_t i, std::size_t n) {
  static constexpr double stops[][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {170, 220, 50}};
  const double t = n <= 1 ? 0.0 : 0.85 * static_cast<double>(i) / static_cast<double>(n - 1);
  const double x = t * 4.0;
  const auto k = std::min<std::size_t>(3, static_cast<std::size_t>(x));
  const double f = x - static_cast<double>(k);
  char buf[16];
  int c[3];
  for (int j = 0; j < 3; ++j) c[j] = static_cast<int>(std::lround(stops[k][j] + f * (stops[k + 1][j] - stops[k][j])));
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

std::string mix(const double a[3], const double b[3], double t) {
  char buf[16];
  int c[3];
  for (int j = 0; j < 3; ++j) c[j] = static_cast<int>(std::lround(a[j] + t * (b[j] - a[j])));
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

int point_type(std::size_t i) {
  static constexpr int pts[] = {7, 5, 9, 11, 13};
  return pts[i % 5];
}

// ---------------------------------------------------------------- the script

std::string Script::block(const std::vector<int>& cols, const std::string& filter) {
  const std::string name = "$d" + std::to_string(++blocks_);
  tables_ += "set table " + name + "\nplot " + gp_quote(csv_) + " using ";
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (i) tables_ += ':';
    tables_ += std::to_string(cols[i]);
  }
  tables_ += " with table";
  if (!filter.empty()) tables_ += " if (" + filter + ")";
  tables_ += "\n";
  return name;
}

std::string Script::text(const Figure& f, const Csv& csv) const {
  std::ostringstream s;
  s << "# Figure " << f.number << " of the fragsim study report: " << f.name << "\n"
    << "# Written by fragsim's report generator. Re-plot with: gnuplot " << f.name << ".gp\n"
    << "# (run in this folder; writes " << f.name << ".svg and " << f.name << ".png)\n"
    << "# Data: " << csv_ << " (columns:";
  for (std::size_t i = 0; i < csv.columns.size(); ++i) s << " " << i + 1 << "=" << csv.columns[i];
  s << ")\n"
    << "set encoding utf8\n"
    << "set datafile separator comma\n"
    << "set datafile columnheaders\n"
    << "# one datablock per curve, picked from the CSV\n"
    << tables_ << "unset table\n"
    << "set datafile separator whitespace\n"
    << "set datafile nocolumnheaders\n"
    << "set grid lc rgb \"#dddddd\" lw 1\n"
    << "set border lc rgb \"#333333\"\n"
    << "set key box lc rgb \"#bbbbbb\" opaque samplen 2.5 spacing 1.1\n"
    << "set samples 500\n"
    << "set mxtics\nset mytics\n"
    << settings.str() << "set terminal svg size " << kWidthPx << "," << kHeightPx
    << " font \"sans,16\" enhanced background \"#ffffff\"\n"
    << "set output " << gp_quote(f.name + ".svg") << "\n"
    << "plot \\\n";
  for (std::size_t i = 0; i < items.size(); ++i) s << "  " << items[i] << (i + 1 < items.size() ? ", \\\n" : "\n");
  s << "set terminal pngcairo size " << kWidthPx << "," << kHeightPx
    << " font \"sans,15\" enhanced background \"#ffffff\"\n"
    << "set output " << gp_quote(f.name + ".png") << "\n"
    << "replot\n"
    << "set output\n";
  return s.str();
}

std::string eq_filter(int c, double v) {
  return "abs($" + std::to_string(c) + " - (" + g17(v) + ")) <= 1e-9 * abs(" + g17(v) + ") + 1e-300";
}

std::string log_tics(const char* axis, double lo, double hi) {
  if (!(lo > 0.0) || !(hi > lo) || std::log10(hi / lo) >= 2.0) return {};
  std::string s = std::string("set ") + axis + "tics (";
  bool first = true;
  for (int k = static_cast<int>(std::floor(std::log10(lo))) - 1; k <= static_cast<int>(std::ceil(std::log10(hi)));
       ++k) {
    const double decades = std::log10(hi / lo);
    const std::vector<double> ms = decades < 0.6   ? std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}
                                   : decades < 1.2 ? std::vector<double>{1, 2, 3, 5, 7}
                                                   : std::vector<double>{1, 2, 5};
    for (const double m : ms) {
      const double v = m * std::pow(10.0, k);
      if (v < lo / 1.5 || v > hi * 1.5) continue;
      s += (first ? "" : ", ") + gp_quote(fmt_num(v, 3, Style::gnuplot)) + " " + g17(v);
      first = false;
    }
  }
  return s + ")\n";
}

std::string log_axis(const char* axis, double lo, double hi, double below, double above) {
  if (!(lo > 0.0) || !(hi >= lo) || !std::isfinite(hi) || !(below > 1.0) || !(above > 1.0)) return {};
  const double a = lo / below, b = hi * above;
  return std::string("set ") + axis + "range [" + g17(a) + ":" + g17(b) + "]\n" + log_tics(axis, a, b);
}

// ---------------------------------------------------------------- running gnuplot

namespace {

std::string read_head(const fs::path& path, std::size_t max_chars) {
  std::ifstream in(path);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (s.size() > max_chars) s = s.substr(0, max_chars) + "\n...";
  return s;
}

/// Marks the figure failed with gnuplot's exit status and message (kept in its .log),
/// and says so on std::cerr.
void mark_failed(const Ctx& ctx, Figure& f, int status) {
  f.status = Figure::Status::failed;
  const std::string msg = read_head(ctx.dir / (f.name + ".log"), 2000);
  std::string why = "exit status " + std::to_string(status);
  if (status == 0) why += ", but " + f.name + ".svg or " + f.name + ".png is missing or empty";
  std::error_code ec;
  const auto space = fs::space(ctx.dir, ec);
  if (!ec && space.available < (std::uintmax_t{1} << 20))
    why += "; the disk has " + std::to_string(space.available / 1024) +
           " KiB free: free space and run `fragsim report` again";
  f.reason = "gnuplot failed (" + escape_markup(why) + ") on <a href=\"" + f.name + ".gp\">" + f.name +
             ".gp</a>; its output, kept in <a href=\"" + f.name + ".log\">" + f.name + ".log</a>:<pre>" +
             escape_markup(msg) + "</pre>";
  std::cerr << "fragsim report: gnuplot failed on " << (ctx.dir / (f.name + ".gp")).string() << " (" << why << "):\n"
            << msg << "\n";
}

}  // namespace

void run_gnuplot(const Ctx& ctx, Figure& f, const Script& script, const Csv& csv) {
  const fs::path gp = ctx.dir / (f.name + ".gp");
  const fs::path svg = ctx.dir / (f.name + ".svg");
  const fs::path png = ctx.dir / (f.name + ".png");
  const fs::path log = ctx.dir / (f.name + ".log");
  write_text(gp, script.text(f, csv));
  std::error_code ec;
  fs::remove(svg, ec);
  fs::remove(png, ec);
  const std::string cmd = "cd " + sh_quote(ctx.dir.string()) + " && gnuplot " + sh_quote(f.name + ".gp") + " > " +
                          sh_quote(f.name + ".log") + " 2>&1";
  const int status = std::system(cmd.c_str());
  const bool outputs = fs::exists(svg) && fs::file_size(svg) > 0 && fs::exists(png) && fs::file_size(png) > 0;
  if (status != 0 || !outputs) {
    mark_failed(ctx, f, status);
    return;
  }
  fs::remove(log, ec);
  f.status = Figure::Status::drawn;
  f.image = f.name + ".png";
  f.vector = f.name + ".svg";
}

}  // namespace fragsim::report_detail
