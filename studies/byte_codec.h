// Results as bytes, for the ranks of a distributed run (studies/distributed_for.h): a small
// explicit format, not a general serialiser. Integers are fixed-width little-endian, a double
// is its 64 raw bits (so -0, every NaN payload and the subnormals come back exactly: the
// round trip is the identity on bits), a string is its length and its bytes.
#pragma once

#include <bit>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace obsverify {

class ByteWriter {
 public:
  void U64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void I64(std::int64_t v) { U64(static_cast<std::uint64_t>(v)); }
  void F64(double v) { U64(std::bit_cast<std::uint64_t>(v)); }
  void Bool(bool v) { bytes_.push_back(v ? 1 : 0); }
  void Str(std::string_view s) {
    U64(s.size());
    bytes_.append(s);
  }
  template <class E>
  requires std::is_enum_v<E>
  void Enum(E e) { I64(static_cast<std::int64_t>(e)); }

  const std::string& bytes() const { return bytes_; }
  std::string Take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

// Reads what a ByteWriter wrote, in the same order; a short or malformed input throws
// ByteCodecError (the bytes came from another process: never trusted to be complete).
class ByteCodecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}

  std::uint64_t U64() {
    Need(8);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes_[pos_ + i])) << (8 * i);
    pos_ += 8;
    return v;
  }
  std::int64_t I64() { return static_cast<std::int64_t>(U64()); }
  double F64() { return std::bit_cast<double>(U64()); }
  bool Bool() {
    Need(1);
    const char c = bytes_[pos_++];
    if (c != 0 && c != 1) throw ByteCodecError("result bytes: a flag is neither 0 nor 1");
    return c == 1;
  }
  std::string Str() {
    const std::uint64_t n = U64();
    Need(n);
    std::string s(bytes_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  template <class E>
  requires std::is_enum_v<E> E Enum() { return static_cast<E>(I64()); }

  bool AtEnd() const { return pos_ == bytes_.size(); }
  // Every byte was read: a decoder that reads less than was written is out of step with it.
  void ExpectEnd() const {
    if (!AtEnd()) throw ByteCodecError("result bytes: trailing bytes after the last field");
  }

 private:
  void Need(std::uint64_t n) const {
    if (n > bytes_.size() - pos_) throw ByteCodecError("result bytes: truncated");
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

// The number of fields of an aggregate (a codec's guard: a field added to a result struct must
// be added to its codec too, or a distributed run would silently drop it).
namespace byte_codec_detail {
struct AnyField {
  template <class T>
  operator T() const;  // only named in unevaluated contexts
};
}  // namespace byte_codec_detail
template <class T, class... Fields>
constexpr std::size_t AggregateFieldCount() {
  if constexpr (requires { T{Fields{}..., byte_codec_detail::AnyField{}}; })
    return AggregateFieldCount<T, Fields..., byte_codec_detail::AnyField>();
  else
    return sizeof...(Fields);
}

// The codecs of plain values, for DistributedFor over doubles, flags and vectors of them.
inline void Encode(ByteWriter& w, double v) { w.F64(v); }
inline void Decode(ByteReader& r, double* v) { *v = r.F64(); }
inline void Encode(ByteWriter& w, long v) { w.I64(v); }
inline void Decode(ByteReader& r, long* v) { *v = static_cast<long>(r.I64()); }
inline void Encode(ByteWriter& w, const std::string& v) { w.Str(v); }
inline void Decode(ByteReader& r, std::string* v) { *v = r.Str(); }

template <class T>
void Encode(ByteWriter& w, const std::vector<T>& v) {
  w.U64(v.size());
  for (const T& x : v) Encode(w, x);
}
template <class T>
void Decode(ByteReader& r, std::vector<T>* v) {
  const std::uint64_t n = r.U64();
  v->clear();
  for (std::uint64_t i = 0; i < n; ++i) Decode(r, &v->emplace_back());
}
template <class T>
void Encode(ByteWriter& w, const std::optional<T>& v) {
  w.Bool(v.has_value());
  if (v) Encode(w, *v);
}
template <class T>
void Decode(ByteReader& r, std::optional<T>* v) {
  if (r.Bool()) {
    Decode(r, &v->emplace());
  } else {
    v->reset();
  }
}

}  // namespace obsverify
