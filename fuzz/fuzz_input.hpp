#pragma once
// The loaders read files: each fuzz target writes libFuzzer's input to a file in a scratch
// folder of its own (made once under $TMPDIR, removed at exit) and hands the loader its path.
// An input the loader refuses (videt::Error, with its one-line message) is the expected end of
// most runs; anything else that escapes — another exception, a crash, a sanitizer report, a leak,
// a hang, memory beyond libFuzzer's limit — is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace videt::fuzz {

class ScratchFolder {
public:
    static ScratchFolder& get() {
        static ScratchFolder folder;
        return folder;
    }
    const std::filesystem::path& path() const { return path_; }
    ~ScratchFolder() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }

private:
    ScratchFolder() {
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/videt-fuzz-XXXXXX";
        if (::mkdtemp(pattern.data()) == nullptr) {
            std::perror("videt fuzz: mkdtemp");
            std::abort();
        }
        path_ = pattern;
    }
    std::filesystem::path path_;
};

// Writes the input as `name` in the scratch folder (replacing the previous one); returns its path.
inline std::string write_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path p = ScratchFolder::get().path() / name;
    std::FILE* f = std::fopen(p.c_str(), "wb");
    if (!f || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
        std::perror(p.c_str());
        std::abort();
    }
    return p.string();
}

}  // namespace videt::fuzz
