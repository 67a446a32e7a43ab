// The relief sinks of a run: direct calls, or a latest-wins slot and a thread each.
#include "pipeline/relief_sinks.hpp"

#include <exception>

#include "videt/error.hpp"

namespace videt::pipeline {
namespace {

ReliefFrame view_of(const auto& copy) {
    return {copy.index, copy.capture_s, copy.has_left ? &copy.left : nullptr, &copy.disparity, &copy.model,
            copy.max_disparity_px};
}

}  // namespace

ReliefSinks::ReliefSinks(std::vector<ReliefSink*> sinks, bool threaded) {
    for (ReliefSink* sink : sinks) {
        auto c = std::make_unique<Channel>();
        c->sink = sink;
        c->own_thread = threaded && sink->delivery() == SinkDelivery::own_thread;
        if (c->own_thread) c->slots = std::make_unique<realtime::LatestValue<ReliefCopy>>();
        channels_.push_back(std::move(c));
    }
}

ReliefSinks::~ReliefSinks() { finish(); }

void ReliefSinks::prepare(const ReliefFrame& shape) {
    for (auto& c : channels_) {
        if (!c->own_thread) continue;
        for (int i = 0; i < realtime::LatestValue<ReliefCopy>::kSlots; ++i) {
            ReliefCopy& slot = c->slots->slot(i);
            if (shape.left) slot.left = *shape.left;
            slot.disparity = *shape.disparity;
            slot.model = *shape.relief;
        }
        c->thread = std::thread([this, ch = c.get()] { serve(*ch); });
    }
}

void ReliefSinks::begin(const RunInfo& run) {
    for (auto& c : channels_) c->sink->begin(run);
}

void ReliefSinks::tell(const ReliefFrame& f) {
    for (auto& c : channels_) {
        if (!c->own_thread) {
            try {
                c->sink->relief(f);
            } catch (const std::exception& e) {
                throw Error("relief sink " + c->sink->name() + ": " + e.what());
            }
            c->reliefs.fetch_add(1, std::memory_order_relaxed);
            continue;
        }
        ReliefCopy& copy = c->slots->write_slot();  // its storage reused: same sizes, no allocation
        copy.index = f.index;
        copy.capture_s = f.capture_s;
        copy.has_left = f.left != nullptr;
        if (f.left) copy.left = *f.left;
        copy.disparity = *f.disparity;
        copy.model = *f.relief;
        copy.max_disparity_px = f.max_disparity_px;
        if (c->slots->publish()) c->dropped.fetch_add(1, std::memory_order_relaxed);
        c->sequence.fetch_add(1);
        c->sequence.notify_one();
    }
}

// A sink's thread: the newest relief each time one is there; after stop, the one still waiting.
void ReliefSinks::serve(Channel& c) {
    try {
        for (;;) {
            const std::uint64_t seen = c.sequence.load();
            if (c.slots->refresh()) {
                c.sink->relief(view_of(c.slots->read_slot()));
                c.reliefs.fetch_add(1, std::memory_order_relaxed);
                continue;
            }
            if (c.stop.load()) return;
            c.sequence.wait(seen);
        }
    } catch (const std::exception& e) {
        fail(c, e.what());
    } catch (...) {
        fail(c, "an exception that is not a std::exception");
    }
}

void ReliefSinks::fail(const Channel& c, const std::string& what) {
    const std::lock_guard lock(error_mutex_);
    if (error_.empty()) error_ = "relief sink " + c.sink->name() + ": " + what;
}

void ReliefSinks::finish() {
    for (auto& c : channels_) {
        if (!c->thread.joinable()) continue;
        c->stop = true;
        c->sequence.fetch_add(1);
        c->sequence.notify_one();
        c->thread.join();
    }
}

void ReliefSinks::end(const PipelineMetrics& final_metrics) {
    for (auto& c : channels_) c->sink->end(final_metrics);
}

std::string ReliefSinks::error() const {
    const std::lock_guard lock(error_mutex_);
    return error_;
}

void ReliefSinks::fill(std::vector<SinkMetrics>& out) const {
    for (const auto& c : channels_)
        out.push_back({c->sink->name(), c->reliefs.load(),
                       c->own_thread ? c->dropped.load() : c->sink->reliefs_dropped()});
}

}  // namespace videt::pipeline
