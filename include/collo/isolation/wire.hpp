// SPDX-License-Identifier: MIT
#pragma once
// The bytes a child process sends back to its parent (isolation/process_pool.hpp): a Writer that
// appends values to a buffer, a Reader that takes them back in the same order, and a Codec per
// type. Both ends are the same program (a fork), so values are sent in the machine's own
// representation: bitwise, with no text round trip.
//
//   collo::wire::Writer w;
//   w.put(solution);                      // any type with a collo::wire::Codec
//   collo::wire::Reader r(w.bytes());
//   collo::Solution back = r.get<collo::Solution>();
//
// Codecs exist for arithmetic types and enums, std::string, std::vector, std::optional, dynamic
// Eigen matrices and vectors, nlp::EvaluationStats, NlpResult and Solution. A type of your own
// gets one by specialising collo::wire::Codec:
//
//   template <>
//   struct collo::wire::Codec<my::Pair> {
//     static void write(Writer& w, const my::Pair& p) { w.put(p.first); w.put(p.second); }
//     static void read(Reader& r, my::Pair& p) { r.get(p.first); r.get(p.second); }
//   };
//
// WARNINGS
// 1. A Reader that runs out of bytes throws collo::Error: a truncated message is reported, never
//    read past.

#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "collo/error.hpp"
#include "collo/solution.hpp"

namespace collo {
namespace wire {

class Writer;
class Reader;

/// How a T is written and read back; specialise it for your own types (see the file comment).
template <class T, class Enable = void>
struct Codec;

/// A T that has a Codec.
template <class T>
concept Encodable = requires(Writer& w, Reader& r, const T& in, T& out) {
  Codec<T>::write(w, in);
  Codec<T>::read(r, out);
};

/// Appends values to a byte buffer.
class Writer {
 public:
  /// Appends n raw bytes.
  void raw(const void* data, std::size_t n) { bytes_.append(static_cast<const char*>(data), n); }
  /// Appends `value` through its Codec.
  template <Encodable T>
  void put(const T& value) {
    Codec<T>::write(*this, value);
  }
  /// The bytes so far.
  const std::string& bytes() const { return bytes_; }
  /// The bytes, moved out.
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

/// Reads values back from bytes, in the order they were written.
class Reader {
 public:
  /// Reads from `bytes`, which must outlive the reader.
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}

  /// The next n raw bytes; throws collo::Error if fewer remain.
  void raw(void* data, std::size_t n) {
    COLLO_CHECK(n <= remaining(), "isolated result is truncated: "
                                      << n << " bytes wanted at byte " << at_ << " of "
                                      << bytes_.size() << " (expected the whole message)");
    std::memcpy(data, bytes_.data() + at_, n);
    at_ += n;
  }
  /// The next value, through its Codec.
  template <Encodable T>
  void get(T& value) {
    Codec<T>::read(*this, value);
  }
  /// The next value, through its Codec, returned.
  template <Encodable T>
  T get() {
    T value{};
    get(value);
    return value;
  }
  /// A count of `element_size`-byte elements, refused if the message cannot hold that many (so
  /// that a corrupt count never becomes a huge allocation).
  std::size_t count(std::size_t element_size) {
    std::uint64_t n = 0;
    raw(&n, sizeof n);
    COLLO_CHECK(element_size == 0 || n <= remaining() / element_size,
                "isolated result is corrupt: a count of " << n << " at byte " << at_ - sizeof n
                                                          << " exceeds the " << remaining()
                                                          << " bytes left");
    return static_cast<std::size_t>(n);
  }
  /// Bytes not yet read.
  std::size_t remaining() const { return bytes_.size() - at_; }
  /// True when every byte has been read.
  bool done() const { return at_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  std::size_t at_ = 0;
};

inline void put_count(Writer& w, std::size_t n) {
  const std::uint64_t n64 = n;
  w.raw(&n64, sizeof n64);
}

/// Numbers and enums: their bytes.
template <class T>
struct Codec<T, std::enable_if_t<std::is_arithmetic_v<T> || std::is_enum_v<T>>> {
  ///@{
  /// Writes (reads) the value.
  static void write(Writer& w, const T& v) { w.raw(&v, sizeof v); }
  static void read(Reader& r, T& v) { r.raw(&v, sizeof v); }
  ///@}
};

/// Strings: the length, then the characters.
template <>
struct Codec<std::string> {
  ///@{
  /// Writes (reads) the value.
  static void write(Writer& w, const std::string& s) {
    put_count(w, s.size());
    w.raw(s.data(), s.size());
  }
  static void read(Reader& r, std::string& s) {
    s.resize(r.count(1));
    r.raw(s.data(), s.size());
  }
  ///@}
};

/// Vectors (not of bool): the size, then each element.
template <class T>
struct Codec<std::vector<T>, std::enable_if_t<!std::is_same_v<T, bool>>> {
  ///@{
  /// Writes (reads) the value.
  static void write(Writer& w, const std::vector<T>& v) {
    put_count(w, v.size());
    for (const T& e : v) w.put(e);
  }
  static void read(Reader& r, std::vector<T>& v) {
    // Every element takes at least one byte, which bounds the count.
    v.assign(r.count(std::is_arithmetic_v<T> ? sizeof(T) : 1), T{});
    for (T& e : v) r.get(e);
  }
  ///@}
};

/// Optionals: a flag, then the value if present.
template <class T>
struct Codec<std::optional<T>> {
  ///@{
  /// Writes (reads) the value.
  static void write(Writer& w, const std::optional<T>& v) {
    w.put(v.has_value());
    if (v) w.put(*v);
  }
  static void read(Reader& r, std::optional<T>& v) {
    if (r.get<bool>())
      v.emplace(r.get<T>());
    else
      v.reset();
  }
  ///@}
};

/// Eigen matrices of numbers: the dimensions, then the entries.
template <class Scalar, int Rows, int Cols, int Options, int MaxRows, int MaxCols>
struct Codec<Eigen::Matrix<Scalar, Rows, Cols, Options, MaxRows, MaxCols>,
             std::enable_if_t<std::is_arithmetic_v<Scalar>>> {
  using M = Eigen::Matrix<Scalar, Rows, Cols, Options, MaxRows, MaxCols>;  ///< the matrix type
  ///@{
  /// Writes (reads) the value.
  static void write(Writer& w, const M& m) {
    const std::int64_t rows = m.rows(), cols = m.cols();
    w.raw(&rows, sizeof rows);
    w.raw(&cols, sizeof cols);
    w.raw(m.data(), sizeof(Scalar) * static_cast<std::size_t>(m.size()));
  }
  static void read(Reader& r, M& m) {
    std::int64_t rows = 0, cols = 0;
    r.raw(&rows, sizeof rows);
    r.raw(&cols, sizeof cols);
    COLLO_CHECK(
        rows >= 0 && cols >= 0 && (Rows == Eigen::Dynamic || rows == Rows) &&
            (Cols == Eigen::Dynamic || cols == Cols) &&
            (rows == 0 || static_cast<std::uint64_t>(cols) <=
                              r.remaining() / sizeof(Scalar) / static_cast<std::uint64_t>(rows)),
        "isolated result is corrupt: a " << rows << " x " << cols << " matrix with "
                                         << r.remaining() << " bytes left");
    m.resize(rows, cols);
    r.raw(m.data(), sizeof(Scalar) * static_cast<std::size_t>(m.size()));
  }
  ///@}
};

/// Evaluation statistics: their bytes (trivially copyable).
template <>
struct Codec<nlp::EvaluationStats> {
  static_assert(std::is_trivially_copyable_v<nlp::EvaluationStats>);
  ///@{
  /// Writes (reads) the value.
  static void write(Writer& w, const nlp::EvaluationStats& s) { w.raw(&s, sizeof s); }
  static void read(Reader& r, nlp::EvaluationStats& s) { r.raw(&s, sizeof s); }
  ///@}
};

/// An NLP result: field by field.
template <>
struct Codec<NlpResult> {
  ///@{
  /// Writes (reads) the value.
  static void write(Writer& w, const NlpResult& s) {
    w.put(s.status);
    w.put(s.solver);
    w.put(s.solver_status);
    w.put(s.message);
    w.put(s.iterations);
    w.put(s.objective);
    w.put(s.solve_seconds);
    w.put(s.primal);
    w.put(s.constraint_multipliers);
    w.put(s.bound_multipliers_lower);
    w.put(s.bound_multipliers_upper);
  }
  static void read(Reader& r, NlpResult& s) {
    r.get(s.status);
    r.get(s.solver);
    r.get(s.solver_status);
    r.get(s.message);
    r.get(s.iterations);
    r.get(s.objective);
    r.get(s.solve_seconds);
    r.get(s.primal);
    r.get(s.constraint_multipliers);
    r.get(s.bound_multipliers_lower);
    r.get(s.bound_multipliers_upper);
  }
  ///@}
};

/// Every field, the point map included.
template <>
struct Codec<Solution> {
  /// Applies io to every field of s, in one order for writing and reading.
  template <class S, class IO>
  static void fields(S& s, IO&& io) {
    io(s.status);
    io(s.solver);
    io(s.solver_status);
    io(s.message);
    io(s.iterations);
    io(s.objective);
    io(s.constraint_violation);
    io(s.worst_violation);
    io(s.solve_seconds);
    io(s.eval_seconds);
    io(s.evaluations);
    io(s.variables);
    io(s.constraints);
    io(s.intervals);
    io(s.stages);
    io(s.nq);
    io(s.nu);
    io(s.nf);
    io(s.na);
    io(s.t);
    io(s.x);
    io(s.stage);
    io(s.u);
    io(s.node);
    io(s.primal);
    io(s.multipliers.constraints);
    io(s.multipliers.lower);
    io(s.multipliers.upper);
    io(s.point_map.parts);
    io(s.point_map.block_names);
    io(s.point_map.block_columns);
  }
  ///@{
  /// Writes (reads) the value.
  static void write(Writer& w, const Solution& s) {
    fields(s, [&](const auto& v) { w.put(v); });
  }
  static void read(Reader& r, Solution& s) {
    fields(s, [&](auto& v) { r.get(v); });
  }
  ///@}
};

}  // namespace wire

}  // namespace collo
