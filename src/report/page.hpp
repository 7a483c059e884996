#pragma once
// index.html: a self-contained page (the CSS of report.css inline, relative links only)
// with the provenance, the fit windows, the figures and the tables.
#include <string>
#include <vector>

#include "report/data.hpp"
#include "report/figure.hpp"

namespace fragsim::report_detail {

/// The whole page of the figures `figs`.
std::string page(const Ctx& ctx, const std::vector<Figure>& figs);

}  // namespace fragsim::report_detail
