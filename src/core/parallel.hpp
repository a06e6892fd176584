#pragma once
// When a loop is worth a team of OpenMP threads.
#include <cstddef>

namespace sphfsi {

/// Loops of a few operations per value that read fewer values than this stay on one thread:
/// starting and joining a team costs a few microseconds, as much as one thread's work on a few
/// thousand values (docs/performance.md, eighth and tenth rounds). Either way each value is
/// computed the same, so results do not depend on it.
inline constexpr std::size_t parallel_from = 8192;

inline bool worth_a_team(std::size_t values) { return values >= parallel_from; }

}  // namespace sphfsi
