// open_source: parses a source specification and opens the source it names; frame splitting.
#include "videt/pipeline/source.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <mutex>
#include <vector>

#include "pipeline/file_sources.hpp"
#include "videt/error.hpp"
#include "videt/pipeline/synthetic_scene.hpp"

namespace videt::pipeline {
namespace {

std::vector<SourceOpener>& openers() {
    static std::vector<SourceOpener> list;
    return list;
}
std::mutex& openers_mutex() {
    static std::mutex m;
    return m;
}

const char* kKinds = "synthetic:person, pairs:LEFT,RIGHT, sbs:FILE, interlaced:FILE or camera:N[,M]";

}  // namespace

void register_source_opener(SourceOpener opener) {
    std::lock_guard lock(openers_mutex());
    auto& list = openers();
    if (std::find(list.begin(), list.end(), opener) == list.end()) list.push_back(opener);
}

bool is_image_file_name(const std::string& path) {
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos) return false;
    std::string ext = path.substr(dot + 1);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == "png" || ext == "pgm" || ext == "ppm" || ext == "pnm";
}

void split_side_by_side(const ImageU8& frame, ImageU8& left, ImageU8& right, const std::string& what) {
    if (frame.width() % 2 != 0 || frame.width() < 2)
        throw Error(what + ": a side-by-side frame needs an even width (got " + std::to_string(frame.width()) + ")");
    const int w = frame.width() / 2, h = frame.height(), c = frame.channels();
    if (c != 1) throw Error(what + ": side-by-side frame must be gray here");
    left.resize(w, h);
    right.resize(w, h);
    for (int y = 0; y < h; ++y) {
        std::memcpy(left.row(y), frame.row(y), static_cast<std::size_t>(w));
        std::memcpy(right.row(y), frame.row(y) + w, static_cast<std::size_t>(w));
    }
}

void split_line_interlaced(const ImageU8& frame, ImageU8& left, ImageU8& right, const std::string& what) {
    if (frame.height() % 2 != 0 || frame.height() < 2)
        throw Error(what + ": a line-interlaced frame needs an even height (got " + std::to_string(frame.height()) + ")");
    const int w = frame.width(), h = frame.height() / 2;
    if (frame.channels() != 1) throw Error(what + ": line-interlaced frame must be gray here");
    left.resize(w, h);
    right.resize(w, h);
    for (int y = 0; y < h; ++y) {
        std::memcpy(left.row(y), frame.row(2 * y), static_cast<std::size_t>(w));
        std::memcpy(right.row(y), frame.row(2 * y + 1), static_cast<std::size_t>(w));
    }
}

std::unique_ptr<StereoSource> open_source(const std::string& spec, const SourceOptions& options) {
    const auto colon = spec.find(':');
    if (colon == std::string::npos || colon + 1 >= spec.size())
        throw ParameterError("source", spec + ": expected " + kKinds);
    const std::string kind = spec.substr(0, colon), argument = spec.substr(colon + 1);
    if (!(options.frame_rate_hz > 0.0) || options.frame_rate_hz > 1000.0) throw ParameterError("SourceOptions::frame_rate_hz", "must be in (0, 1000] Hz");
    if (kind == "synthetic") {
        if (argument != "person") throw ParameterError("source", spec + ": the built-in synthetic scene is 'person'");
        return std::make_unique<SyntheticSource>(
            person_scene(options.width, options.height, options.max_disparity, options.seed), options.frame_rate_hz,
            argument);
    }
    if (kind == "pairs") {
        const auto comma = argument.find(',');
        if (comma == std::string::npos || comma == 0 || comma + 1 >= argument.size())
            throw ParameterError("source", spec + ": expected pairs:LEFT,RIGHT (printf patterns or folders)");
        return open_image_pairs(argument.substr(0, comma), argument.substr(comma + 1), options);
    }
    if (kind == "sbs" || kind == "interlaced") {
        const StillLayout layout = kind == "sbs" ? StillLayout::side_by_side : StillLayout::line_interlaced;
        if (is_image_file_name(argument)) return open_still_stereo_image(argument, layout, options);
    } else if (kind != "camera") {
        throw ParameterError("source", spec + ": unknown kind '" + kind + "' (expected " + kKinds + ")");
    }
    {
        std::lock_guard lock(openers_mutex());
        for (SourceOpener opener : openers())
            if (auto source = opener(kind, argument, options)) return source;
    }
    throw ParameterError("source", spec + ": " + (kind == "camera" ? "cameras" : "video files") +
                                       " need the OpenCV adapter, and this videt was built without OpenCV");
}

}  // namespace videt::pipeline
