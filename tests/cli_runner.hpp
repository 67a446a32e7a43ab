#pragma once
// Runs the `videt` command in a shell and captures its exit code, stdout and stderr.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace videt::test {

struct CliResult {
    int exit_code = -1;
    std::string out, err;
    int err_lines() const {
        int n = 0;
        for (char c : err) n += c == '\n';
        return n;
    }
};

inline std::string read_text(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

// Runs `program args` with no input, its output and errors captured in files in dir.
inline CliResult run_program(const std::string& program, const std::string& args, const std::filesystem::path& dir) {
    const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
    const std::string cmd = program + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = read_text(out);
    r.err = read_text(err);
    return r;
}

inline CliResult run_cli(const std::string& args, const std::filesystem::path& dir) { return run_program(VIDET_CLI, args, dir); }

inline std::string data_path(const std::string& rel) { return std::string(VIDET_DATA_DIR) + "/" + rel; }

}  // namespace videt::test
