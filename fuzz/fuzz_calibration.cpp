// Fuzz target: a stereo calibration file (CALIB.json, calibration/calibration.hpp).
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "videt/calibration/calibration.hpp"
#include "videt/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = videt::fuzz::write_input("calib.json", data, size);
    try {
        const videt::calibration::StereoCalibration c = videt::calibration::read_calibration(path);
        (void)videt::calibration::calibration_json(c);  // what was accepted can be written again
    } catch (const videt::Error&) {
    }
    return 0;
}
