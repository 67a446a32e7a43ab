// Loading the OpenCV adapter's module on first use (opencv_adapter.hpp).
#include "opencv_adapter.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>

#include "videt/error.hpp"
#include "videt/pipeline/source.hpp"

namespace videt::cli {
namespace {

namespace fs = std::filesystem;

const opencv::OpenCvAdapter& load(const std::string& path) {
    // RTLD_NOW: a symbol the module needs and the command lacks fails here, in one message,
    // not later in the middle of a run.
    void* module = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module) {
        const char* why = ::dlerror();
        throw Error("the OpenCV adapter " + path + " cannot be loaded (" + (why ? why : "no reason given") +
                    "); videt calibrate, videos and cameras need it (VIDET_OPENCV_ADAPTER names another file)");
    }
    auto entry = reinterpret_cast<opencv::OpenCvAdapterEntry>(::dlsym(module, opencv::kOpenCvAdapterEntry));
    const opencv::OpenCvAdapter* adapter = entry ? entry() : nullptr;
    if (!adapter)
        throw Error("the OpenCV adapter " + path + " has no entry " + opencv::kOpenCvAdapterEntry +
                    " (not a videt-opencv module)");
    if (std::strcmp(adapter->videt_version, VIDET_VERSION) != 0 || adapter->size != sizeof(opencv::OpenCvAdapter))
        throw Error("the OpenCV adapter " + path + " comes from videt " + adapter->videt_version +
                    ", this command is videt " + VIDET_VERSION + " (install both from one build)");
    // The module stays loaded until the process ends: its sources and OpenCV's threads live on.
    return *adapter;
}

std::unique_ptr<pipeline::StereoSource> open_on_demand(const pipeline::SourceSpec& spec,
                                                       const pipeline::SourceOptions& options) {
    // The core asks its openers only for the kinds it cannot open itself (sbs and interlaced
    // that are not still images, and cameras), so the module loads for those alone.
    return opencv_adapter().open_video_source(spec, options);
}

// The file to load (opencv_adapter.hpp).
std::string opencv_adapter_path() {
    if (const char* env = std::getenv("VIDET_OPENCV_ADAPTER"); env && *env) return env;
    std::error_code ec;
    const fs::path exe_dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
    const fs::path installed = exe_dir / VIDET_OPENCV_ADAPTER_FROM_BINDIR / opencv::kOpenCvAdapterFile;
    for (const fs::path& candidate : {exe_dir / "lib/videt" / opencv::kOpenCvAdapterFile, installed})
        if (fs::is_regular_file(candidate, ec)) return candidate.lexically_normal().string();
    return installed.lexically_normal().string();
}

}  // namespace

const opencv::OpenCvAdapter& opencv_adapter() {
    // Loaded once (a throw leaves it unloaded, and the next call tries again).
    static const opencv::OpenCvAdapter& adapter = load(opencv_adapter_path());
    return adapter;
}

void register_opencv_sources_on_demand() { pipeline::register_source_opener(&open_on_demand); }

}  // namespace videt::cli
