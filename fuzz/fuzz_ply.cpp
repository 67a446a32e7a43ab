// Fuzz target: the PLY relief reader (binary little-endian vertices on a regular grid), and the
// relief input loader that sends a .ply there.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "videt/error.hpp"
#include "videt/relief/import.hpp"
#include "videt/relief/relief_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = videt::fuzz::write_input("input.ply", data, size);
    try {
        videt::relief::read_ply_relief(path);
    } catch (const videt::Error&) {
    }
    try {
        videt::relief::load_relief_input(path, videt::relief::ReliefInputOptions{});
    } catch (const videt::Error&) {
    }
    return 0;
}
