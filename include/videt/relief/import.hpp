#pragma once
// Reading a relief model back from a file: the binary little-endian PLY that this project's
// writer makes (write_ply: `videt relief -o X.ply`, `videt explore --export-relief X.ply`), its
// vertices on a regular grid (x = i·s, y = j·s, z = height, mm) — back to the height grid, then
// through the model builder with an identity height curve. Throws videt::Error naming the file
// for anything else (ASCII PLY, missing x/y/z, vertices off a grid, truncated data).
// Limits, checked before anything is allocated: at most kMaxReliefVertices vertices (as many as
// the largest grid has points), whose declared bytes the file must hold, spanning a grid of at
// most kMaxReliefGridPoints points (relief_model.hpp), each side at most kMaxImageSide.
#include <cstdint>
#include <string>

#include "videt/relief/relief_model.hpp"

namespace videt::relief {

inline constexpr std::int64_t kMaxReliefVertices = kMaxReliefGridPoints;

ReliefModel read_ply_relief(const std::string& path);

}  // namespace videt::relief
