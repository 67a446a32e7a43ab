// Fuzz target: the PNG, JPEG and PNM readers (8/16-bit gray and RGB, 8-bit JPEG, P2/P3/P5/P6),
// told apart by the file's signature: the header alone (read_image_info), the decoder at native
// depth (read_image), the 8-bit conversions, and the same file read as a disparity map (which a
// JPEG is refused as).
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = videt::fuzz::write_input("input.png", data, size);
    try {
        videt::read_image_info(path);
    } catch (const videt::Error&) {
    }
    try {
        const videt::DecodedImage image = videt::read_image(path);
        (void)image;
        videt::read_gray8(path);
        videt::read_image8(path);
        videt::read_disparity(path, 4.0);
    } catch (const videt::Error&) {
    }
    return 0;
}
