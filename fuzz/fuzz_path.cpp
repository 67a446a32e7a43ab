// Fuzz target: an exploration path file (one "x y" point in mm per line, # comments).
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "videt/error.hpp"
#include "videt/haptics/user/exploration_path.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = videt::fuzz::write_input("path.txt", data, size);
    try {
        const videt::haptics::ExplorationPath p = videt::haptics::ExplorationPath::from_file(path);
        (void)p.points().size();
    } catch (const videt::Error&) {
    }
    return 0;
}
