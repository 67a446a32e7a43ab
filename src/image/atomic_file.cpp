#include "atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <unistd.h>

#include "videt/error.hpp"

namespace videt {

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
    temp_path_ = path + ".part-" + std::to_string(::getpid());
    file_ = std::fopen(temp_path_.c_str(), "wb");
    if (!file_) throw Error(path + ": cannot write: " + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
    if (file_) {
        std::fclose(file_);
        std::remove(temp_path_.c_str());
    }
}

void AtomicFile::write(const void* data, std::size_t bytes) {
    if (bytes && std::fwrite(data, 1, bytes, file_) != bytes)
        throw Error(path_ + ": write failed: " + std::strerror(errno));
}

void AtomicFile::commit() {
    const bool flushed = std::fflush(file_) == 0;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!flushed || !closed) {
        std::remove(temp_path_.c_str());
        throw Error(path_ + ": write failed: " + std::strerror(errno));
    }
    if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
        const int err = errno;
        std::remove(temp_path_.c_str());
        throw Error(path_ + ": cannot rename into place: " + std::strerror(err));
    }
}

}  // namespace videt
