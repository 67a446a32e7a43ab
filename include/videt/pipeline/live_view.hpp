#pragma once
// LiveView: what a running pipeline tells a live viewer (videt/viewer/live_viewer.hpp serves it
// to web pages) — a relief sink (every stereo frame with its relief, relief_sink.hpp) that is
// also told the haptic state decimated to about 60 Hz and the live metrics, and that fills the
// viewer's part of the metrics. The pipeline calls it from its own threads, so every call copies
// what it needs and returns at once: it never blocks, and the viewer does its work on threads of
// its own.
#include "videt/haptics/session/trace.hpp"
#include "videt/pipeline/metrics.hpp"
#include "videt/pipeline/relief_sink.hpp"

namespace videt::pipeline {

class LiveView : public ReliefSink {
public:
    std::string name() const override { return "viewer"; }
    SinkDelivery delivery() const override { return SinkDelivery::at_once; }
    virtual void haptic(const haptics::TraceRow& row) = 0;  // the calling thread, in order, ~60 Hz
    virtual void metrics(const PipelineMetrics& live) = 0;  // the calling thread, ~4 Hz
    // The viewer's counters (the calling thread, after the run, before and after end()).
    virtual void fill(ViewerMetrics& m) const = 0;
};

// One haptic row in this many goes to LiveView::haptic (1 kHz → 62.5 Hz).
inline constexpr int kLiveViewTickStride = 16;

}  // namespace videt::pipeline
