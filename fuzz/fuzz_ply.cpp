// Fuzz target: the relief model readers — PLY (binary little-endian vertices on a regular grid),
// OBJ (`v X Y Z` lines) and glTF binary (the POSITION accessor) — each given the same input, and
// the relief input loader, which tells them apart by signature (and .obj by name).
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "videt/error.hpp"
#include "videt/relief/import.hpp"
#include "videt/relief/relief_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = videt::fuzz::write_input("input.ply", data, size);
    for (auto reader : {videt::relief::read_ply_relief, videt::relief::read_obj_relief, videt::relief::read_glb_relief}) {
        try {
            reader(path);
        } catch (const videt::Error&) {
        }
    }
    for (const char* name : {"input.ply", "input.obj"}) {
        try {
            videt::relief::load_relief_input(videt::fuzz::write_input(name, data, size), videt::relief::ReliefInputOptions{});
        } catch (const videt::Error&) {
        }
    }
    return 0;
}
