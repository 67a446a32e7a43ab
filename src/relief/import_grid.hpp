#pragma once
// The part every relief model reader shares (PLY, OBJ, glTF binary): vertex positions (mm,
// model frame: x right, y up, z height) that lie on a regular grid x = i·s, y = j·s, as
// mesh_arrays() writes them, back to the height grid and the ReliefModel built from it.
#include <string>
#include <vector>

#include "videt/relief/relief_model.hpp"

namespace videt::relief {

struct GridVertices {
    std::vector<float> x, y, z;  // one entry per vertex, mm
};

// The model whose grid the vertices lie on: spacing fitted from the positions, heights from z
// (at least 0), the points no vertex covers invalid and their cells dropped, through the model
// builder with an identity height curve. Throws videt::Error naming `path` (and `format`, "PLY",
// "OBJ", "glTF") for a vertex that is not finite or lies off a grid of at most
// kMaxReliefGridPoints points and kMaxImageSide a side.
ReliefModel relief_from_grid_vertices(const std::string& path, const char* format, const GridVertices& v);

}  // namespace videt::relief
