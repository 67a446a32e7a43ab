// Any source's frames, rectified with a calibration (pipeline/rectified_source.hpp).
#include "videt/calibration/rectify.hpp"
#include "videt/pipeline/rectified_source.hpp"

namespace videt::pipeline {
namespace {

class RectifiedSource final : public StereoSource {
public:
    RectifiedSource(std::unique_ptr<StereoSource> raw, const calibration::StereoCalibration& c, const std::string& file)
        : raw_(std::move(raw)), file_(file), rectifier_((calibration::check_image_size(c, raw_->width(), raw_->height(), file),
                                                        calibration::StereoRectifier(c, file))) {}
    std::string description() const override { return raw_->description() + ", rectified by " + file_; }
    int width() const override { return rectifier_.width(); }
    int height() const override { return rectifier_.height(); }
    double frame_rate_hz() const override { return raw_->frame_rate_hz(); }
    bool live() const override { return raw_->live(); }
    bool next(StereoFrame& frame) override {
        if (!raw_->next(raw_frame_)) return false;
        rectifier_.rectify(raw_frame_.left, raw_frame_.right, frame.left, frame.right);
        frame.ground_truth_px = ImageF32();
        frame.index = raw_frame_.index;
        frame.source_time_s = raw_frame_.source_time_s;
        return true;
    }

private:
    std::unique_ptr<StereoSource> raw_;
    std::string file_;
    calibration::StereoRectifier rectifier_;
    StereoFrame raw_frame_;  // the raw pair, its storage reused frame after frame
};

}  // namespace

std::unique_ptr<StereoSource> rectified_source(std::unique_ptr<StereoSource> raw,
                                               const calibration::StereoCalibration& calibration,
                                               const std::string& calibration_file) {
    return std::make_unique<RectifiedSource>(std::move(raw), calibration, calibration_file);
}

}  // namespace videt::pipeline
