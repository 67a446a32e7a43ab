#pragma once
// Recorder: `--record DIR` — disparity/frame_NNNNNN.pfm (each written whole and renamed into
// place), frames.csv and trace.csv (whole lines, flushed as they go), metrics.json (rewritten
// whole and renamed). A run stopped at any moment leaves only complete files.
#include <cstdio>
#include <optional>
#include <string>

#include "videt/image.hpp"
#include "videt/pipeline/metrics.hpp"
#include "videt/haptics/session/trace.hpp"

namespace videt::pipeline {

class Recorder {
public:
    // Creates the folder (and disparity/ inside it); throws videt::Error naming it when it cannot.
    Recorder(const std::string& dir, int wires);
    ~Recorder();
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    void disparity(std::int64_t frame, const ImageF32& disparity_px);
    void frame_row(std::int64_t frame, double source_time_s, double capture_s, double stereo_ms, double relief_ms,
                   double bad_1px_share);
    void trace_row(const haptics::TraceRow& row);
    void flush();
    void metrics(const PipelineMetrics& m);

private:
    std::string dir_;
    std::FILE* frames_ = nullptr;
    std::FILE* trace_ = nullptr;
    std::optional<haptics::TraceCsvWriter> trace_writer_;
};

}  // namespace videt::pipeline
