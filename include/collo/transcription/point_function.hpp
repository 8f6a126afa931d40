// SPDX-License-Identifier: MIT
#pragma once
// A user's function of declared reads, as an AD block evaluates it.
//
// A constraint or cost given reads(h0, ..., h_{N-1}) (variables.hpp) is differentiated over
// exactly those N variables. The block hands it z, their values in that order; PointFunction
// calls the user's g(z[0], ..., z[N-1]) and stores what g returns: a scalar for one row, or
// anything indexable with M entries (Vector<T, M>, std::array<T, M>) for M rows. A g that knows
// its structure may also provide the pieces of a local function, with their one signature
// (nlp/local_function.hpp): g.jacobian(z, p, J) and g.weighted_hessian(z, p, w, h), z its reads in
// order and p unused (0). They are forwarded, and must equal their AD counterparts.
// Tutorial: docs/tutorial.md, step 5.

#include <array>
#include <cstddef>
#include <type_traits>
#include <utility>

namespace collo::detail {

template <class G, class Sequence>
struct callable_with_reads;
template <class G, std::size_t... I>
struct callable_with_reads<G, std::index_sequence<I...>>
    : std::bool_constant<std::is_invocable_v<
          const G&,
          std::conditional_t<true, const double&, std::integral_constant<std::size_t, I>>...>> {};

/// g takes exactly N values: a function that names more (or fewer) reads than it was given does
/// not satisfy this, so the call that adds it does not compile.
template <class G, std::size_t N>
concept CallableWithReads = callable_with_reads<G, std::make_index_sequence<N>>::value;

template <class R, class Out>
void store_rows(const R& r, Out& out, int rows) {
  if constexpr (requires { r[0]; }) {
    for (int i = 0; i < rows; ++i) out[i] = r[i];
  } else {
    out[0] = r;
  }
}

/// Calls g with the N entries of z as separate arguments.
template <std::size_t N, class G, class Z>
decltype(auto) call_with_reads(const G& g, const Z& z) {
  return [&]<std::size_t... I>(std::index_sequence<I...>)->decltype(auto) { return g(z[I]...); }
  (std::make_index_sequence<N>{});
}

/// A user's function g, with the pieces g brings (jacobian, weighted_hessian; the local-function
/// signature) forwarded: the base of the two wrappers below.
template <class G>
struct ForwardsPieces {
  G g;  ///< the user's function
  template <std::size_t W, std::size_t R, std::size_t P>
  void weighted_hessian(const std::array<double, W>& z, double p, const std::array<double, R>& w,
                        std::array<double, P>& h) const requires requires(const G& f) {
    f.weighted_hessian(z, p, w, h);
  }
  { g.weighted_hessian(z, p, w, h); }
  template <std::size_t W, std::size_t J>
  void jacobian(const std::array<double, W>& z, double p, std::array<double, J>& d) const requires
      requires(const G& f) {
    f.jacobian(z, p, d);
  }
  { g.jacobian(z, p, d); }
};

/// g over N reads with M rows (a constraint), called as the AD block calls a local function.
template <std::size_t N, int M, class G>
struct PointFunction : ForwardsPieces<G> {
  template <class Z, class Out>
  void operator()(const Z& z, double, Out& out) const {
    store_rows(call_with_reads<N>(this->g, z), out, M);
  }
};

/// The number of rows bounds of type B stand for: 1 for a scalar, the size of a fixed vector.
template <class B>
constexpr int rows_of() {
  if constexpr (std::is_arithmetic_v<B>)
    return 1;
  else
    return static_cast<int>(B::SizeAtCompileTime);
}

/// A function of a whole point's view (Layout::view), as an AD block calls it: z holds the point
/// variables a constraint reads, in declaration order, and `slots` says where each part's entry
/// is in z. It forwards g's own pieces, if g has them.
template <class Layout, class G>
struct WholePointFunction : ForwardsPieces<G> {
  std::array<int, Layout::nx + Layout::nw> slots;
  /// The slots of a function that reads the whole point.
  static std::array<int, Layout::nx + Layout::nw> every_slot() {
    std::array<int, Layout::nx + Layout::nw> all;
    for (int i = 0; i < Layout::nx + Layout::nw; ++i) all[i] = i;
    return all;
  }
  template <class Z, class Out>
  void operator()(const Z& z, double, Out& out) const {
    this->g(Layout::view(z.data(), slots.data()), out);
  }
};

}  // namespace collo::detail
