#pragma once
// videt::Error — the one exception type the library throws for bad input or bad parameters.
// Its message is a single line that names the file or parameter and the problem, ready for stderr.
// ParameterError names a parameter of the library's API as `Type::field` (for example
// `ExploreOptions::seconds`), so that a program can tell its users which of its own options was
// wrong: the `videt` command maps each such name to its flag (apps/parameter_flags.cpp).
#include <stdexcept>
#include <string>

namespace videt {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class ParameterError : public Error {
public:
    ParameterError(const std::string& parameter, const std::string& problem)
        : Error(parameter + ": " + problem), parameter_(parameter), problem_(problem) {}
    const std::string& parameter() const { return parameter_; }
    const std::string& problem() const { return problem_; }

private:
    std::string parameter_;
    std::string problem_;
};

}  // namespace videt
