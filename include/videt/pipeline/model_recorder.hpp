#pragma once
// ModelRecorder: a relief sink (relief_sink.hpp) that writes the reliefs it takes to a folder as
// models, DIR/relief_NNNNNN.<format> (NNNNNN: the frame's index; PLY by default, textured with
// the frame's left view where the format takes a texture), each written whole and renamed into
// place (relief/export.hpp). It runs on a thread of its own on the real clock: a slow disk only
// makes it miss reliefs (its drops in relief_sinks), never the video side.
#include <atomic>
#include <cstdint>
#include <string>

#include "videt/pipeline/relief_sink.hpp"
#include "videt/relief/export.hpp"

namespace videt::pipeline {

class ModelRecorder final : public ReliefSink {
public:
    // Creates the folder; throws videt::ParameterError naming ModelRecorder::dir when it cannot.
    explicit ModelRecorder(std::string dir, relief::ReliefFormat format = relief::ReliefFormat::ply);

    std::string name() const override { return "model_recorder"; }
    // Writes the frame's relief (an empty one, no valid disparity at all, is skipped). Throws
    // videt::Error for a file it cannot write (the run then ends with it).
    void relief(const ReliefFrame& frame) override;

    std::int64_t models_written() const { return written_.load(std::memory_order_relaxed); }
    std::int64_t empty_skipped() const { return skipped_.load(std::memory_order_relaxed); }
    // The file of frame `index`.
    std::string path_of(std::int64_t index) const;

private:
    std::string dir_;
    relief::ReliefFormat format_;
    std::atomic<std::int64_t> written_{0}, skipped_{0};
};

}  // namespace videt::pipeline
