#pragma once
// A flat binary image of plain values and vectors of them, for checkpoints: what is written
// is read back bit for bit on the same machine and build (native byte order; the
// checkpoint's header names the code version, and another version's checkpoint is refused).
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace fragsim {

class BlobWriter {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    buf_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    pod(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) buf_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  template <class A, class B>
  void vec(const std::vector<std::pair<A, B>>& v) {  // std::pair is not trivially copyable
    std::vector<A> a;
    std::vector<B> b;
    for (const auto& [x, y] : v) {
      a.push_back(x);
      b.push_back(y);
    }
    vec(a);
    vec(b);
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    buf_ += s;
  }
  [[nodiscard]] const std::string& bytes() const { return buf_; }

 private:
  std::string buf_;
};

/// Reads what BlobWriter wrote, in the same order; throws std::runtime_error at the first
/// read past the end (a truncated or foreign image).
class BlobReader {
 public:
  explicit BlobReader(std::string_view bytes) : p_(bytes.data()), end_(bytes.data() + bytes.size()) {}
  template <class T>
  void pod(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof v);
    std::memcpy(&v, p_, sizeof v);
    p_ += sizeof v;
  }
  template <class T>
  T pod() {
    T v{};
    pod(v);
    return v;
  }
  template <class T>
  void vec(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto n = pod<std::uint64_t>();
    if (n > static_cast<std::uint64_t>(end_ - p_) / (sizeof(T) > 0 ? sizeof(T) : 1)) fail();
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), p_, n * sizeof(T));
    p_ += n * sizeof(T);
  }
  template <class A, class B>
  void vec(std::vector<std::pair<A, B>>& v) {
    std::vector<A> a;
    std::vector<B> b;
    vec(a);
    vec(b);
    if (a.size() != b.size()) fail();
    v.resize(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) v[k] = {a[k], b[k]};
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s(p_, n);
    p_ += n;
    return s;
  }
  [[nodiscard]] bool done() const { return p_ == end_; }

 private:
  void need(std::uint64_t n) const {
    if (n > static_cast<std::uint64_t>(end_ - p_)) fail();
  }
  [[noreturn]] static void fail() { throw std::runtime_error("the checkpoint is truncated or damaged"); }
  const char* p_;
  const char* end_;
};

}  // namespace fragsim
