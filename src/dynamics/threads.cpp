#include "dynamics/threads.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace fragsim {

int available_cores() {
#ifdef _OPENMP
  return std::max(1, omp_get_num_procs());
#else
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
#endif
}

namespace {

/// OMP_NUM_THREADS as one positive integer (its first entry, as OpenMP reads a list), or 0
/// when it is unset or not a positive integer.
int omp_num_threads_env() {
  const char* s = std::getenv("OMP_NUM_THREADS");
  if (s == nullptr || *s == '\0') return 0;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (errno != 0 || end == s || (*end != '\0' && *end != ',') || v < 1 || v > 4096) return 0;
  return static_cast<int>(v);
}

}  // namespace

int automatic_threads(std::size_t polygons) {
  const int env = omp_num_threads_env();
  const int wanted = env > 0 ? env : available_cores();
  const std::size_t useful = std::max<std::size_t>(1, polygons / kPolygonsPerThread);
  return static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(wanted), useful));
}

int resolve_threads(int requested, std::size_t polygons) {
  return requested > 0 ? requested : automatic_threads(polygons);
}

}  // namespace fragsim
