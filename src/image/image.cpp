#include "videt/image.hpp"

#include "videt/error.hpp"

namespace videt {

ImageU8 to_gray(const ImageU8& image) {
    if (image.channels() == 1) return image;
    if (image.channels() != 3) throw Error("to_gray: expected 1 or 3 channels, got " + std::to_string(image.channels()));
    ImageU8 gray(image.width(), image.height(), 1);
    const std::uint8_t* src = image.data();
    std::uint8_t* dst = gray.data();
    const std::size_t n = static_cast<std::size_t>(image.width()) * image.height();
    for (std::size_t i = 0; i < n; ++i, src += 3)
        dst[i] = static_cast<std::uint8_t>((77 * src[0] + 150 * src[1] + 29 * src[2] + 128) >> 8);
    return gray;
}

}  // namespace videt
