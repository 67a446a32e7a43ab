#pragma once
// videt::Error — the one exception type the library throws for bad input or bad parameters.
// Its message is a single line that names the file or option and the problem, ready for stderr.
#include <stdexcept>
#include <string>

namespace videt {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace videt
