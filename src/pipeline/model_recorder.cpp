// The models of a run, one file per relief taken.
#include "videt/pipeline/model_recorder.hpp"

#include <cstdio>
#include <filesystem>

#include "videt/error.hpp"

namespace videt::pipeline {

ModelRecorder::ModelRecorder(std::string dir, relief::ReliefFormat format) : dir_(std::move(dir)), format_(format) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) throw ParameterError("ModelRecorder::dir", dir_ + ": cannot create the folder: " + ec.message());
}

std::string ModelRecorder::path_of(std::int64_t index) const {
    char name[64];
    std::snprintf(name, sizeof name, "relief_%06lld.%s", static_cast<long long>(index), relief::to_string(format_));
    return (std::filesystem::path(dir_) / name).string();
}

void ModelRecorder::relief(const ReliefFrame& frame) {
    if (!frame.relief || frame.relief->empty()) {
        skipped_.fetch_add(1, std::memory_order_relaxed);
        return;
    }
    const bool textured = frame.left && format_ != relief::ReliefFormat::stl;
    relief::write_relief(path_of(frame.index), *frame.relief, textured ? *frame.left : ImageU8{});
    written_.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace videt::pipeline
