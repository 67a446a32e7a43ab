#pragma once
// Whether a device's tension loop is stable: one wire's TensionController driving its simulated
// WireActuator (the thimble held still, so that the cable is as stiff as it gets at that
// length), its set-point ramped from tension_min_n to tension_max_n at ramp_n_per_s, held there
// until 0.4 s after the ramp began and ramped back, at the shortest and at the longest wire the
// workspace allows.
// Parameters each within its physical range can combine into a loop that rings far beyond the
// limit: a drum-cable mode too fast for the 1 kHz loop (a 1e-7 kg m^2 rotor on a 1e4 N cable
// peaks at 660 N against 20 N here, and reached 76 N in `videt explore`). No cut-out can hold a
// loop that is unstable on its own, so such a device is refused before it is used. The bar is
// set for gross instability, not for tuning: the built-in three-wire device itself, held rigidly
// at its shortest wire (179 mm), holds 20 N swinging by 5 N and peaks at 22.1 N; in a session the
// finger's compliance damps that, and what is left is the cut-out's (TensionMonitor) to catch.
#include <string>

#include "videt/haptics/device/wire_device_config.hpp"

namespace videt::haptics {

// The response at one wire length (mm): peak true tension over the whole test, and the swing
// (max − min) and mean of the true tension over the last 100 ms at the high and at the low
// set-point (the low phase is reported, not judged: a heavy rotor may let the cable go slack
// for a moment after the ramp down).
struct TensionStepResponse {
    double peak_n = 0.0;
    double high_swing_n = 0.0, high_mean_n = 0.0;
    double low_swing_n = 0.0, low_mean_n = 0.0;
};
TensionStepResponse tension_step_response(const WireDeviceConfig& device, double wire_length_mm, double ramp_n_per_s);

// Throws videt::Error naming `source` unless, at both lengths, the tension stays finite, peaks at
// most 1.5 tension_max_n and swings by at most 0.5 tension_max_n over the last 100 ms at
// tension_max_n. The message names the parameters that set the loop.
void check_tension_loop(const WireDeviceConfig& device, double ramp_n_per_s, const std::string& source);

}  // namespace videt::haptics
