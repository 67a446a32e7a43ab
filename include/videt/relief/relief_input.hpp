#pragma once
// A relief to explore, from what a user has on disk: a disparity map (read_disparity: PFM, or
// 8/16-bit PNG/PNM with disparity = value / disparity_scale), optionally cropped to a region and
// built with `params`, or a relief model saved by this project's writers as PLY, OBJ or GLB
// (import.hpp). STL, VRML and text glTF are refused with one line that says what is read.
#include <array>
#include <memory>
#include <string>

#include "videt/relief/relief_model.hpp"

namespace videt::relief {

struct ReliefInputOptions {
    double disparity_scale = 0.0;      // PNG/PNM input: disparity = value / scale; needed for them
    bool crop = false;                 // use only the region below (disparity input)
    std::array<int, 4> crop_px{};      // x, y, width, height in pixels
    ReliefParams params;               // the relief defaults: 160 mm wide, 30 mm high
};

// Tells a model from a disparity map (relief_input_kind). Throws videt::Error naming the file,
// or videt::ParameterError naming the ReliefInputOptions field, on bad input.
std::shared_ptr<const ReliefModel> load_relief_input(const std::string& path, const ReliefInputOptions& options);

enum class ReliefInputKind { disparity, ply, obj, glb };
// What the file is: by its signature a PLY ("ply" and a line end), a GLB ("glTF") or a map
// (PFM, PNG, PNM, JPEG: `disparity`, which read_disparity then reads or refuses); OBJ, which has
// no signature, by the extension .obj. Throws videt::Error, one line naming the file and saying
// what is read, for STL (.stl or "solid"), VRML (.wrl or "#VRML"), .gltf and anything else.
ReliefInputKind relief_input_kind(const std::string& path);
// Whether relief_input_kind is a model (PLY, OBJ, GLB), not a map.
bool is_relief_model(const std::string& path);

// ReliefModel::build of a map read from `path`: a map the builder cannot use (too small for
// the step, more than one channel) is blamed on the file; a bad parameter stays a
// videt::ParameterError naming the ReliefParams field.
ReliefModel build_from_disparity(const ImageF32& map, const ReliefParams& params, const std::string& path);

// "X,Y,W,H" in pixels, each an int; throws videt::ParameterError naming `parameter` otherwise.
std::array<int, 4> parse_crop(const std::string& text, const std::string& parameter = "ReliefInputOptions::crop_px");

}  // namespace videt::relief
