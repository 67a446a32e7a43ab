#pragma once
// Reading a relief model back from a file this project's writers made (`videt relief -o X`,
// `videt explore --export-relief X.ply`): PLY (binary little-endian), Wavefront OBJ and glTF
// binary (.glb). Each holds the model's valid vertices on a regular grid (x = i·s, y = j·s,
// z = height, mm), as floats the reader gets back exactly — back to the height grid, then
// through the model builder with an identity height curve: the same model from each of the three
// files of one relief. Throws videt::Error naming the file for anything else (ASCII PLY, missing
// x/y/z, a glTF not laid out as write_gltf lays it, vertices off a grid, truncated data).
// STL and VRML are not read: STL lays dropped cells flat on the floor and adds a base, so the
// model it came from is not in it; VRML is left to the formats above (docs/relief.md).
// Limits, checked before anything is allocated: at most kMaxReliefVertices vertices (as many as
// the largest grid has points), whose declared bytes the file must hold, spanning a grid of at
// most kMaxReliefGridPoints points (relief_model.hpp), each side at most kMaxImageSide.
#include <cstdint>
#include <string>

#include "videt/relief/relief_model.hpp"

namespace videt::relief {

inline constexpr std::int64_t kMaxReliefVertices = kMaxReliefGridPoints;

ReliefModel read_ply_relief(const std::string& path);
// `v X Y Z` lines (write_obj's coordinates are exact float text); everything else is ignored.
ReliefModel read_obj_relief(const std::string& path);
// The POSITION accessor of the first mesh's first primitive (float VEC3, mm) under a first node
// scaled 0.001 (mm to m), as write_gltf writes it.
ReliefModel read_glb_relief(const std::string& path);

}  // namespace videt::relief
