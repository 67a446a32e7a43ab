#pragma once
// encode_png: an 8-bit image (1 or 3 channels) as the bytes of a PNG file, in memory — for
// exporters that embed the texture in the model file (glTF binary).
#include <cstdint>
#include <vector>

#include "videt/image.hpp"

namespace videt::relief {

std::vector<std::uint8_t> encode_png(const ImageU8& image);  // throws videt::Error on failure

}  // namespace videt::relief
