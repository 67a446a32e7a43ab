// Stereo pairs from two image sequences (printf patterns or folders).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <vector>

#include "pipeline/file_sources.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"
#include "videt/stereo/params.hpp"

namespace videt::pipeline {
namespace {

namespace fs = std::filesystem;

// A printf-like pattern with exactly one %d, %Nd or %0Nd (and %% for a percent sign).
struct Pattern {
    std::string prefix, suffix;
    int width = 0;
    bool zero_pad = false;
    std::string format(long long n) const {
        std::string digits = std::to_string(n);
        if (static_cast<int>(digits.size()) < width) digits.insert(0, width - digits.size(), zero_pad ? '0' : ' ');
        return prefix + digits + suffix;
    }
};

Pattern parse_pattern(const std::string& text) {
    Pattern p;
    bool found = false;
    std::string* out = &p.prefix;
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '%') {
            *out += text[i];
            continue;
        }
        if (i + 1 < text.size() && text[i + 1] == '%') {
            *out += '%';
            ++i;
            continue;
        }
        std::size_t j = i + 1;
        if (j < text.size() && text[j] == '0') {
            p.zero_pad = true;
            ++j;
        }
        int width = 0;
        while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) width = width * 10 + (text[j++] - '0');
        if (found || j >= text.size() || text[j] != 'd' || width > 12)
            throw Error(text + ": a pattern needs exactly one %d, %Nd or %0Nd");
        p.width = width;
        found = true;
        out = &p.suffix;
        i = j;
    }
    if (!found) throw Error(text + ": a pattern needs exactly one %d, %Nd or %0Nd");
    return p;
}

// Every frame's file name, from a folder or a pattern.
std::vector<std::string> list_frames(const std::string& where) {
    std::vector<std::string> files;
    std::error_code ec;
    if (where.find('%') == std::string::npos) {
        if (!fs::is_directory(where, ec)) throw Error(where + ": no such folder (expected a folder or a printf pattern)");
        for (const auto& entry : fs::directory_iterator(where, ec))
            if (entry.is_regular_file(ec) && is_image_file_name(entry.path().string()))
                files.push_back(entry.path().string());
        if (ec) throw Error(where + ": cannot list the folder: " + ec.message());
        std::sort(files.begin(), files.end());
        if (files.empty()) throw Error(where + ": the folder holds no PNG/PGM/PPM image");
        return files;
    }
    const Pattern p = parse_pattern(where);
    long long first = fs::exists(p.format(0), ec) ? 0 : 1;
    if (!fs::exists(p.format(first), ec))
        throw Error(where + ": no file matches (tried " + p.format(0) + " and " + p.format(1) + ")");
    for (long long n = first; fs::exists(p.format(n), ec); ++n) files.push_back(p.format(n));
    return files;
}

class ImagePairsSource final : public StereoSource {
public:
    ImagePairsSource(std::string left, std::string right, const SourceOptions& o)
        : left_spec_(std::move(left)), right_spec_(std::move(right)), rate_(o.frame_rate_hz), loop_(o.loop) {
        left_files_ = list_frames(left_spec_);
        right_files_ = list_frames(right_spec_);
        if (left_files_.size() != right_files_.size())
            throw Error(left_spec_ + " has " + std::to_string(left_files_.size()) + " frames but " + right_spec_ +
                        " has " + std::to_string(right_files_.size()));
        // The first pair fixes the size; read it now so that a bad first file fails at open.
        read_pair(0, first_);
        width_ = first_.left.width();
        height_ = first_.left.height();
    }
    std::string description() const override {
        return "pairs " + left_spec_ + ", " + right_spec_ + ": " + std::to_string(left_files_.size()) + " frames " +
               std::to_string(width_) + "x" + std::to_string(height_);
    }
    int width() const override { return width_; }
    int height() const override { return height_; }
    double frame_rate_hz() const override { return rate_; }
    bool next(StereoFrame& frame) override {
        std::size_t k = static_cast<std::size_t>(count_ % static_cast<long long>(left_files_.size()));
        if (!loop_ && count_ >= static_cast<long long>(left_files_.size())) return false;
        if (count_ == 0) {
            std::swap(frame.left, first_.left);
            std::swap(frame.right, first_.right);
        } else {
            read_pair(k, frame);
        }
        if (frame.left.width() != width_ || frame.left.height() != height_)
            throw Error(left_files_[k] + ": " + std::to_string(frame.left.width()) + "x" +
                        std::to_string(frame.left.height()) + " differs from the first frame's " +
                        std::to_string(width_) + "x" + std::to_string(height_));
        stamp_next_frame(frame, count_, rate_);
        return true;
    }

private:
    void read_pair(std::size_t k, StereoFrame& out) {
        check_stereo_pair_files(left_files_[k], right_files_[k], stereo::kMaxStereoPixels);  // before decoding
        out.left = read_gray8(left_files_[k]);
        out.right = read_gray8(right_files_[k]);
        if (!out.left.same_size(out.right))
            throw Error(right_files_[k] + ": " + std::to_string(out.right.width()) + "x" +
                        std::to_string(out.right.height()) + " differs from " + left_files_[k] + " (" +
                        std::to_string(out.left.width()) + "x" + std::to_string(out.left.height()) + ")");
    }
    std::string left_spec_, right_spec_;
    std::vector<std::string> left_files_, right_files_;
    double rate_;
    bool loop_;
    StereoFrame first_;
    int width_ = 0, height_ = 0;
    long long count_ = 0;
};

}  // namespace

std::unique_ptr<StereoSource> open_image_pairs(const std::string& left, const std::string& right,
                                               const SourceOptions& options) {
    return std::make_unique<ImagePairsSource>(left, right, options);
}

}  // namespace videt::pipeline
