// Fuzz target: a Middlebury scene folder's scene.json (the views beside it are present, so
// that every field is read and checked).
#include <cstddef>
#include <cstdint>
#include <fstream>

#include "fuzz_input.hpp"
#include "videt/error.hpp"
#include "videt/eval/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path folder = videt::fuzz::ScratchFolder::get().path();
    static const bool views = [&] {
        for (const char* name : {"left.png", "right.png", "gt.png"}) std::ofstream(folder / name) << "";
        return true;
    }();
    (void)views;
    videt::fuzz::write_input("scene.json", data, size);
    try {
        videt::eval::read_scene(folder);
    } catch (const videt::Error&) {
    }
    return 0;
}
