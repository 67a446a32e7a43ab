// Fuzz target: the PFM reader (1 or 3 channels, either byte order, rows bottom to top), the
// disparity reader that takes a 1-channel PFM as it is, and the depth tag reader: the same input
// as the side file PFM.json of a fixed PFM (is_tagged_depth_map parses it as JSON).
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
    static const std::uint8_t kTaggedPfm[] = "Pf\n2 1\n-1.0\n\0\0\x80\x3f\0\0\0\x40";  // 1.0, 2.0
    const std::string tagged = videt::fuzz::write_input("tagged.pfm", kTaggedPfm, sizeof kTaggedPfm - 1);
    videt::fuzz::write_input("tagged.pfm.json", data, size);
    try {
        videt::is_tagged_depth_map(tagged);
    } catch (const videt::Error&) {
    }
    return 0;
}
