#pragma once
// `--serve [ADDR:]PORT` and `--allow-control` for the commands that run the pipeline (run, demo):
// the live viewer (docs/viewer.md) started before the run, its URL on stderr, its counters in the
// metrics (the viewer fills them). A videt built without the viewer refuses --serve with one line saying so.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "videt/pipeline/pipeline.hpp"

namespace videt::cli {

struct ServeOptions {
    std::string listen;          // empty: no viewer
    bool allow_control = false;
};

void add_serve_options(CLI::App* command, ServeOptions& options);

// The viewer of one run: attached to the pipeline (a LiveView: it fills its part of the metrics).
class ServedViewer {
public:
    // Starts it when options.listen is set (else a no-op); prints "videt COMMAND: viewer at URL"
    // on stderr (the URL with its token), and a second line when other machines can reach it.
    // Throws videt::Error (a port in use, a bad address, a missing page file).
    ServedViewer(const ServeOptions& options, const char* command);
    ~ServedViewer();
    void attach(pipeline::PipelineAttachments& attachments);  // view and steering

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace videt::cli
