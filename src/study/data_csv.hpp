#pragma once
// The writer of the report's data files (report/data_files.hpp) for `fragsim analyze`
// (study/analyze.cpp, study/analyze_critical.cpp).
#include <cstddef>
#include <exception>
#include <filesystem>
#include <fstream>

#include "io/atomic_file.hpp"
#include "report/data_files.hpp"

namespace fragsim {

/// A data file of the report (data_files.hpp) written row by row with full precision; NaN is
/// written as "nan". A row must have a value for every column of its file (checked at compile
/// time). It appears under its name, complete, when the DataCsv goes out of scope (an AtomicFile),
/// and not at all when an exception ends the scope. A failed write (disk full) throws from the
/// destructor.
template <std::size_t N>
class DataCsv {
 public:
  DataCsv(const std::filesystem::path& dir, const data_files::DataFile<N>& f) : file_(dir / f.file()), out_(file_.stream()) {
    out_.precision(10);
    out_ << f.header() << '\n';
  }
  DataCsv(const DataCsv&) = delete;
  DataCsv& operator=(const DataCsv&) = delete;
  ~DataCsv() noexcept(false) {
    if (std::uncaught_exceptions() == unwinding_) file_.commit();
  }
  template <class... T>
  void row(const T&... v) {
    static_assert(sizeof...(T) == N, "a row of a data file has one value per column (data_files.hpp)");
    bool first = true;
    ((out_ << (first ? "" : ",") << v, first = false), ...);
    out_ << '\n';
  }

 private:
  AtomicFile file_;
  std::ofstream& out_;
  int unwinding_ = std::uncaught_exceptions();
};

}  // namespace fragsim
