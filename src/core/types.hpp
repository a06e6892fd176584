#pragma once
// Basic numeric types shared by every layer: double precision, Eigen fixed-size vectors.
#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace sphfsi {

using Real = double;
using Index = std::int32_t;

template <int D> using Vec = Eigen::Matrix<Real, D, 1>;
template <int D> using Mat = Eigen::Matrix<Real, D, D>;
/// GCC's vector type of N doubles (spelt out per N: GCC does not apply a dependent vector_size).
template <int N> struct PackedReals;
template <> struct PackedReals<2> { typedef Real type __attribute__((vector_size(2 * sizeof(Real)))); };
template <> struct PackedReals<4> { typedef Real type __attribute__((vector_size(4 * sizeof(Real)))); };
/// N values computed side by side, one per lane of a packed instruction: the pair loop's
/// neighbours N at a time (2 in SSE2's registers, 4 in AVX2's). Each operation rounds each lane
/// as the scalar operation rounds it (none is fused), so the lanes give the scalar results bit
/// for bit, whichever the width. A scalar operand stands for all lanes.
template <int N> struct Lanes {
  typename PackedReals<N>::type v;

  Lanes() = default;
  Lanes(Real x) {  // implicit, so that 0.5 * lanes reads as it does for a Real
    for (int l = 0; l < N; ++l) v[l] = x;
  }
  /// Lane l = value(l).
  template <class F> static Lanes of(F value) {
    Lanes r;
    for (int l = 0; l < N; ++l) r.v[l] = value(l);
    return r;
  }
  Real operator[](int l) const { return v[l]; }
  Lanes& operator+=(const Lanes& b) { return v += b.v, *this; }
  Lanes& operator-=(const Lanes& b) { return v -= b.v, *this; }
  Lanes& operator*=(const Lanes& b) { return v *= b.v, *this; }
  Lanes& operator/=(const Lanes& b) { return v /= b.v, *this; }
  // The operands by reference: a 32-byte one by value draws GCC's note on the AVX calling
  // convention, which these inline functions never meet.
  friend Lanes operator+(const Lanes& a, const Lanes& b) { return Lanes(a) += b; }
  friend Lanes operator-(const Lanes& a, const Lanes& b) { return Lanes(a) -= b; }
  friend Lanes operator*(const Lanes& a, const Lanes& b) { return Lanes(a) *= b; }
  friend Lanes operator/(const Lanes& a, const Lanes& b) { return Lanes(a) /= b; }
  // Lane by lane: GCC packs these loops into one instruction (sqrt needs -fno-math-errno).
  friend Lanes abs(const Lanes& a) {
    return of([&](int l) { return __builtin_fabs(a.v[l]); });
  }
  friend Lanes sqrt(const Lanes& a) {
    return of([&](int l) { return __builtin_sqrt(a.v[l]); });
  }
};

inline constexpr Real sq(Real x) { return x * x; }

/// Which axis points up: y in 2D, z in 3D. Gravity acts along -up.
template <int D> inline constexpr int up_axis = D - 1;

/// The kind of a particle, as written to frames (`kind` dataset).
enum class Kind : std::uint8_t { fluid = 0, wall = 1, solid = 2 };

/// Bad input from the user: the program prints the message and exits with code 2.
struct InputError : std::runtime_error {
  /// The message is printed as one line: control characters from the input (a newline in a
  /// quoted TOML key, say) are shown escaped.
  explicit InputError(const std::string& message) : std::runtime_error(escape_controls(message)) {}

  static std::string escape_controls(const std::string& s) {
    std::string out;
    for (unsigned char c : s) {
      if (c >= 0x20 && c != 0x7f) {
        out += char(c);
        continue;
      }
      static const char hex[] = "0123456789abcdef";
      out += c == '\n' ? std::string("\\n") : std::string("\\x") + hex[c >> 4] + hex[c & 15];
    }
    return out;
  }
};

/// A run that stopped being physical (NaN, particles leaving the domain, integrator failure):
/// exit code 3.
struct DivergenceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace sphfsi
