#pragma once
// AtomicFile: write a file under a temporary name beside the target, rename on commit().
// Destroyed without commit() (an exception, a failed write), it removes the temporary file,
// so no partial output ever appears under the final name.
#include <cstdio>
#include <string>

namespace videt {

class AtomicFile {
public:
    explicit AtomicFile(const std::string& path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    std::FILE* stream() { return file_; }
    void write(const void* data, std::size_t bytes);
    void write(const std::string& text) { write(text.data(), text.size()); }
    void commit();  // flush, close and rename into place; throws videt::Error on failure

private:
    std::string path_;
    std::string temp_path_;
    std::FILE* file_ = nullptr;
};

}  // namespace videt
