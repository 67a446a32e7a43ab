// `--serve` and `--allow-control` (serve.hpp).
#include "serve.hpp"

#include <cstdio>

#include "videt/error.hpp"
#ifdef VIDET_HAVE_VIEWER
#include "videt/viewer/live_viewer.hpp"
#endif

namespace videt::cli {

void add_serve_options(CLI::App* command, ServeOptions& o) {
    command->add_option("--serve", o.listen,
                        "Serve the live viewer at [ADDR:]PORT (ADDR defaults to 127.0.0.1; port 0: any free port); "
                        "the URL printed carries the run's access token");
    command->add_flag("--allow-control", o.allow_control,
                      "Let the viewer's pages take the finger from the virtual user and move it");
}

#ifdef VIDET_HAVE_VIEWER
struct ServedViewer::Impl {
    haptics::SteeringInput steering;
    std::unique_ptr<viewer::LiveViewer> viewer;
};

ServedViewer::ServedViewer(const ServeOptions& o, const char* command) : impl_(std::make_unique<Impl>()) {
    if (o.listen.empty()) {
        if (o.allow_control) throw Error("--allow-control: only with --serve (the viewer's pages steer the finger)");
        return;
    }
    viewer::LiveViewerOptions vo;
    vo.server.listen = o.listen;
    vo.allow_control = o.allow_control;
    impl_->viewer = std::make_unique<viewer::LiveViewer>(vo, &impl_->steering);
    std::fprintf(stderr, "videt %s: viewer at %s\n", command, impl_->viewer->url().c_str());
    if (const std::string warning = impl_->viewer->reach_warning(); !warning.empty())
        std::fprintf(stderr, "videt %s: %s\n", command, warning.c_str());
    std::fflush(stderr);
}

ServedViewer::~ServedViewer() = default;

void ServedViewer::attach(pipeline::PipelineAttachments& attachments) {
    if (!impl_->viewer) return;
    attachments.view = impl_->viewer.get();
    attachments.steering = &impl_->steering;
}
#else
struct ServedViewer::Impl {};

ServedViewer::ServedViewer(const ServeOptions& o, const char*) {
    if (!o.listen.empty()) throw Error("--serve: this videt was built without the live viewer (VIDET_VIEWER=OFF)");
    if (o.allow_control) throw Error("--allow-control: only with --serve");
}
ServedViewer::~ServedViewer() = default;
void ServedViewer::attach(pipeline::PipelineAttachments&) {}
#endif

}  // namespace videt::cli
