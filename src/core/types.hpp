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
/// Two values computed side by side, one per lane of a packed instruction (SSE2's width for
/// doubles): the pair loop's two neighbours at a time.
using Array2 = Eigen::Array<Real, 2, 1>;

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
