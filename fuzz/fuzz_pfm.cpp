// Fuzz target: the PFM reader (1 or 3 channels, either byte order, rows bottom to top) and the
// disparity reader that takes a 1-channel PFM as it is.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = videt::fuzz::write_input("input.pfm", data, size);
    try {
        videt::read_pfm(path);
    } catch (const videt::Error&) {
    }
    try {
        videt::read_disparity(path, 1.0);
    } catch (const videt::Error&) {
    }
    return 0;
}
