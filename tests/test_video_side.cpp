// VideoSide (src/pipeline/sides.hpp): VSA and the relief rebuild of each frame of a run, and
// the relief sinks told. Its buffers and every relief slot's (the sinks' too) are sized when it
// is made, so no frame of the run allocates, the first included.
#include <gtest/gtest.h>

#include <atomic>

#include "allocation_count.hpp"
#include "pipeline/sides.hpp"
#include "videt/pipeline/source.hpp"

namespace videt::pipeline {
namespace {

TEST(VideoSide, NoFrameOfARunAllocatesTheFirstIncluded) {
    SourceOptions so;
    so.width = 320, so.height = 240, so.max_disparity = 31;
    const auto source = open_source("synthetic:person", so);
    PipelineSettings o;
    o.stereo.max_disparity = so.max_disparity;
    // Frames of the scene moving, taken before the count starts (the source allocates).
    std::vector<FrameSlot> frames(4);
    for (FrameSlot& f : frames) ASSERT_TRUE(source->next(f.frame));
    realtime::LatestValue<ReliefSlot> reliefs(&ReliefSlot::make);
    // Two sinks as on the real clock: one with its slot and thread (the copy into the slot
    // allocates nothing either), one told at once.
    struct QuietSink : ReliefSink {
        SinkDelivery how;
        std::atomic<std::int64_t> told{0};
        explicit QuietSink(SinkDelivery d) : how(d) {}
        std::string name() const override { return "quiet"; }
        SinkDelivery delivery() const override { return how; }
        void relief(const ReliefFrame&) override { told.fetch_add(1); }
    } threaded(SinkDelivery::own_thread), at_once(SinkDelivery::at_once);
    ReliefSinks sinks({&threaded, &at_once}, /*threaded=*/true);
    VideoSide video(o, so.width, so.height, reliefs, &sinks, nullptr, 0.0);
    // The set-up reliefs are no frame's (collect_result reports none for them).
    for (int i = 0; i < realtime::LatestValue<ReliefSlot>::kSlots; ++i) EXPECT_EQ(reliefs.slot(i).frame, -1);
    EXPECT_FALSE(reliefs.fresh());
    const long before = test::allocations();
    for (int pass = 0; pass < 3; ++pass)  // every slot of `reliefs` written more than once
        for (const FrameSlot& f : frames) {
            video.process(f);
            if (pass == 1) reliefs.refresh();  // the reader takes one now and then, as the haptic side does
        }
    EXPECT_EQ(test::allocations() - before, 0);
    EXPECT_EQ(video.frames(), 12);
    sinks.finish();
    EXPECT_EQ(at_once.told.load(), 12);
    EXPECT_GE(threaded.told.load(), 1);
    // What it published is a real relief of the last frame, not the blank set-up one.
    reliefs.refresh();
    EXPECT_EQ(reliefs.read_slot().frame, frames.back().frame.index);
    EXPECT_FALSE(reliefs.read_slot().model->empty());
    EXPECT_GT(reliefs.read_slot().model->bounds().max_mm.z(), 1.0) << "mm: the person stands out of the relief";
}

}  // namespace
}  // namespace videt::pipeline
