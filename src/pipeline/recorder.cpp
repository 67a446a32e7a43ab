// Recording of a pipeline run, complete at every moment.
#include "pipeline/recorder.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "image/atomic_file.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"

namespace videt::pipeline {

Recorder::Recorder(const std::string& dir, int wires) : dir_(dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(fs::path(dir) / "disparity", ec);
    if (ec) throw ParameterError("PipelineSettings::record_dir", dir + ": cannot create the folder: " + ec.message());
    auto open = [&](const char* name) {
        const std::string path = (fs::path(dir) / name).string();
        std::FILE* f = std::fopen(path.c_str(), "w");
        if (!f) throw ParameterError("PipelineSettings::record_dir", path + ": cannot write: " + std::strerror(errno));
        return f;
    };
    frames_ = open("frames.csv");
    trace_ = open("trace.csv");
    std::fprintf(frames_, "frame,source_time_s,capture_s,stereo_ms,relief_ms,bad_1px_share\n");
    trace_writer_.emplace(trace_, wires);
    flush();
}

Recorder::~Recorder() {
    if (frames_) std::fclose(frames_);
    if (trace_) std::fclose(trace_);
}

void Recorder::disparity(std::int64_t frame, const ImageF32& disparity_px) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06lld.pfm", static_cast<long long>(frame));
    write_pfm((std::filesystem::path(dir_) / "disparity" / name).string(), disparity_px);
}

void Recorder::frame_row(std::int64_t frame, double source_time_s, double capture_s, double stereo_ms,
                         double relief_ms, double bad_1px_share) {
    std::fprintf(frames_, "%lld,%.6f,%.6f,%.3f,%.3f,%.6g\n", static_cast<long long>(frame), source_time_s, capture_s,
                 stereo_ms, relief_ms, bad_1px_share);
    std::fflush(frames_);
}

void Recorder::trace_row(const haptics::TraceRow& row) { trace_writer_->write(row); }

void Recorder::flush() {
    std::fflush(frames_);
    std::fflush(trace_);
}

void Recorder::metrics(const PipelineMetrics& m) {
    AtomicFile file((std::filesystem::path(dir_) / "metrics.json").string());
    file.write(m.to_json() + "\n");
    file.commit();
}

}  // namespace videt::pipeline
