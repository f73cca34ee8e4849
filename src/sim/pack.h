#pragma once
// Lane packs: the unit the scheme kernels compute on. A Pack holds 8 springs' values of one
// column; a tile of kTilePacks packs stays in registers while it is stepped many times.
// Every lane of a pack goes through the same IEEE operations (no fused multiply-add, see
// CMakeLists.txt), so a spring's result does not depend on its position, the tile size or the
// thread count.

#include <cstddef>

namespace phasespace::sim {

inline constexpr std::size_t kPackLanes = 8;
typedef double Pack __attribute__((vector_size(kPackLanes * sizeof(double))));

/// Packs stepped together; kTileSprings springs form a tile.
inline constexpr std::size_t kTilePacks = 8;
inline constexpr std::size_t kTileSprings = kTilePacks * kPackLanes;

/// A pack with every lane set to `x`.
inline Pack splat(double x) { return Pack{} + x; }

}  // namespace phasespace::sim
