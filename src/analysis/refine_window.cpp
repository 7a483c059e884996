#include "analysis/refine_window.hpp"

#include <algorithm>
#include <cmath>

namespace fragsim::analysis {

double lattice_value(int k, double spacing) { return std::round(static_cast<double>(k) * spacing * 1e10) / 1e10; }

RefineWindow refine_window(std::span<const TransitionEstimate> estimates, double half_width, double spacing,
                           double grid_lo, double grid_hi, std::span<const double> grid, int max_points) {
  RefineWindow w;
  double lo = INFINITY, hi = -INFINITY;
  for (const TransitionEstimate& e : estimates) {
    if (!std::isfinite(e.value)) continue;
    const double err = std::isfinite(e.error) ? e.error : 0.0;
    lo = std::min(lo, e.value - err);
    hi = std::max(hi, e.value + err);
  }
  if (!(lo <= hi)) return w;
  w.ok = true;
  w.centre = 0.5 * (lo + hi);
  lo = std::max(lo - half_width, grid_lo);
  hi = std::min(hi + half_width, grid_hi);
  w.lo = lo;
  w.hi = hi;
  const double tol = 1e-3 * spacing;
  std::vector<std::pair<int, double>> cand;
  const int k_lo = static_cast<int>(std::ceil(lo / spacing - 1e-9));
  const int k_hi = static_cast<int>(std::floor(hi / spacing + 1e-9));
  for (int k = k_lo; k <= k_hi; ++k) {
    const double v = lattice_value(k, spacing);
    if (!(v > 0.0)) continue;
    const bool held = std::any_of(grid.begin(), grid.end(), [&](double x) { return std::fabs(x - v) <= tol; });
    if (held) {
      w.present.push_back(v);
    } else {
      cand.emplace_back(k, v);
    }
  }
  w.candidates = cand.size();
  if (cand.size() > static_cast<std::size_t>(std::max(0, max_points))) {
    std::stable_sort(cand.begin(), cand.end(), [&](const auto& a, const auto& b) {
      return std::fabs(a.second - w.centre) < std::fabs(b.second - w.centre);
    });
    cand.resize(static_cast<std::size_t>(std::max(0, max_points)));
    std::sort(cand.begin(), cand.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  }
  for (const auto& c : cand) w.added.push_back(c.first);
  return w;
}

}  // namespace fragsim::analysis
