// Fuzz target: a device description (JSON over a built-in base device), read, validated against
// its geometric and physical ranges, and written back.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "videt/error.hpp"
#include "videt/haptics/device/wire_device_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = videt::fuzz::write_input("device.json", data, size);
    try {
        const videt::haptics::WireDeviceConfig config = videt::haptics::load_device_config(path);
        videt::haptics::to_json(config);
    } catch (const videt::Error&) {
    }
    return 0;
}
