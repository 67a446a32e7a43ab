#pragma once
// The `videt` command's flag for each library parameter that a videt::ParameterError names
// (`StereoParams::window` → `--window`); the name itself when no flag sets it. The Python module
// (python/) uses the same table, so that its errors read as the command's.
#include <string>

namespace videt::cli {

std::string flag_for(const std::string& parameter);

}  // namespace videt::cli
