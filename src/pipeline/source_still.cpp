// A still side-by-side or line-interlaced stereo image, delivered as the same pair every frame.
#include "pipeline/file_sources.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"
#include "videt/stereo/params.hpp"

namespace videt::pipeline {
namespace {

// Each view of the still within the matcher's limit; videt::Error naming the file otherwise.
void check_view_size(const std::string& path, StillLayout layout) {
    const ImageInfo info = read_image_info(path);
    const bool sbs = layout == StillLayout::side_by_side;
    const std::int64_t view = sbs ? std::int64_t{info.width / 2} * info.height : std::int64_t{info.width} * (info.height / 2);
    if (view > stereo::kMaxStereoPixels)
        throw Error(path + ": its views (" + std::to_string(sbs ? info.width / 2 : info.width) + "x" +
                    std::to_string(sbs ? info.height : info.height / 2) + ") are more than the stereo matcher takes (" +
                    std::to_string(stereo::kMaxStereoPixels) + " pixels a view)");
}

class StillStereoImage final : public StereoSource {
public:
    StillStereoImage(const std::string& path, StillLayout layout, const SourceOptions& o)
        : path_(path), layout_(layout), rate_(o.frame_rate_hz) {
        check_view_size(path, layout);  // from the header, before decoding
        const ImageU8 frame = read_gray8(path);
        if (layout == StillLayout::side_by_side)
            split_side_by_side(frame, left_, right_, path);
        else
            split_line_interlaced(frame, left_, right_, path);
    }
    std::string description() const override {
        return std::string(layout_ == StillLayout::side_by_side ? "sbs " : "interlaced ") + path_ + " (still, " +
               std::to_string(width()) + "x" + std::to_string(height()) + " per view)";
    }
    int width() const override { return left_.width(); }
    int height() const override { return left_.height(); }
    double frame_rate_hz() const override { return rate_; }
    bool next(StereoFrame& frame) override {
        frame.left = left_;  // same size every time: the copy reuses the frame's storage
        frame.right = right_;
        stamp_next_frame(frame, count_, rate_);
        return true;
    }

private:
    std::string path_;
    StillLayout layout_;
    double rate_;
    ImageU8 left_, right_;
    long long count_ = 0;
};

}  // namespace

std::unique_ptr<StereoSource> open_still_stereo_image(const std::string& path, StillLayout layout,
                                                      const SourceOptions& options) {
    return std::make_unique<StillStereoImage>(path, layout, options);
}

}  // namespace videt::pipeline
