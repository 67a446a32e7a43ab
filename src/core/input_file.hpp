#pragma once
// Input files are sized before they are read: each reader takes only a regular file (a folder,
// a FIFO or a device has no size to check a declared size against) and refuses one larger
// than its format's limit, so that nothing is allocated from a size the file cannot back.
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "videt/error.hpp"

namespace videt::detail {

// The size of the file `st` describes; throws videt::Error naming `path` unless it is regular.
inline std::int64_t regular_size(const struct stat& st, const std::string& path) {
    if (S_ISDIR(st.st_mode)) throw Error(path + ": cannot read: is a folder, not a file");
    if (!S_ISREG(st.st_mode)) throw Error(path + ": cannot read: not a regular file (a pipe or a device has no size to check)");
    return static_cast<std::int64_t>(st.st_size);
}

// The size of the open file `f` (named `path` in errors); throws unless it is a regular file.
inline std::int64_t regular_file_size(std::FILE* f, const std::string& path) {
    struct stat st {};
    if (::fstat(::fileno(f), &st) != 0) throw Error(path + ": cannot read: " + std::strerror(errno));
    return regular_size(st, path);
}

// The size of the regular file at `path`, asked before it is opened (opening a FIFO would wait
// for a writer); throws videt::Error naming it unless it is a regular file.
inline std::int64_t regular_file_size(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) throw Error(path + ": cannot open: " + std::strerror(errno));
    return regular_size(st, path);
}

// Whether `path` names something this process may read (without opening it).
inline bool readable(const std::string& path) { return ::access(path.c_str(), R_OK) == 0; }

// The size of the regular file at `path`, at most max_bytes; throws videt::Error naming the
// file otherwise (`what` names the kind of file: "device file", "path file").
inline std::int64_t input_file_size(const std::string& path, std::int64_t max_bytes, const char* what) {
    const std::int64_t size = regular_file_size(path);
    if (size > max_bytes)
        throw Error(path + ": " + std::to_string(size) + " bytes is more than a " + what + " may hold (" +
                    std::to_string(max_bytes) + " bytes)");
    return size;
}

}  // namespace videt::detail
