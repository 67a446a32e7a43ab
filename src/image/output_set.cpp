#include "output_set.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "videt/error.hpp"

namespace videt {
namespace {

namespace fs = std::filesystem;

constexpr int kHeldSignals[] = {SIGINT, SIGTERM};
constexpr int kHeldCount = 2;
struct sigaction g_default_action[kHeldCount];  // what the holding set restores
volatile std::sig_atomic_t g_held_signal = 0;
extern "C" void hold_signal(int signal) { g_held_signal = signal; }

const char* kind_of(mode_t mode) {
    if (S_ISDIR(mode)) return "a folder";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISSOCK(mode)) return "a socket";
    return S_ISREG(mode) ? "a regular file" : "of an unknown kind";
}

std::string named(const std::string& option, const std::string& path) { return option + " " + path; }

// Holds the signals that would end the process while files are staged (only those whose action
// is the default: a command's own stop handler stays in place). Returns the bits it took.
unsigned hold_signals() {
    unsigned taken = 0;
    for (int i = 0; i < kHeldCount; ++i) {
        struct sigaction current {};
        if (::sigaction(kHeldSignals[i], nullptr, &current) != 0) continue;
        if ((current.sa_flags & SA_SIGINFO) || current.sa_handler != SIG_DFL) continue;
        struct sigaction hold {};
        hold.sa_handler = hold_signal;
        sigemptyset(&hold.sa_mask);
        if (::sigaction(kHeldSignals[i], &hold, &g_default_action[i]) == 0) taken |= 1u << i;
    }
    return taken;
}

void release_signals(unsigned taken) {
    if (!taken) return;
    for (int i = 0; i < kHeldCount; ++i)
        if (taken & (1u << i)) ::sigaction(kHeldSignals[i], &g_default_action[i], nullptr);
    const int held = g_held_signal;
    g_held_signal = 0;
    if (held) ::raise(held);  // the default action: the process ends here
}

}  // namespace

OutputSet::~OutputSet() { discard(); }

OutputSet::File OutputSet::resolve(const std::string& path, const std::string& option, bool need_folder) const {
    File f;
    f.path = path;
    f.option = option;
    fs::path absolute = fs::absolute(path);
    if (!absolute.has_filename()) absolute = absolute.parent_path();  // "rec/" is the folder rec
    f.name = absolute.filename().string();
    const fs::path parent = absolute.parent_path();
    std::error_code ec;
    const fs::path folder = fs::weakly_canonical(parent, ec);
    f.folder = (ec ? parent : folder).string();
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0) {
        f.exists = true;
        f.device = st.st_dev;
        f.inode = st.st_ino;
    } else if (errno != ENOENT && errno != ENOTDIR) {
        throw Error(named(option, path) + ": cannot be checked: " + std::strerror(errno));
    }
    if (need_folder && !f.exists && !is_output_folder(f.folder)) {
        struct stat dir {};
        const std::string shown = fs::path(path).parent_path().empty() ? "." : fs::path(path).parent_path().string();
        if (::stat(parent.c_str(), &dir) != 0) throw Error(named(option, path) + ": the folder " + shown + " does not exist");
        if (!S_ISDIR(dir.st_mode)) throw Error(named(option, path) + ": " + shown + " is not a folder");
    }
    return f;
}

void OutputSet::input(const std::string& path, const std::string& option) {
    File f = resolve(path, option, false);
    if (!f.exists) return;  // the reader names it
    for (const File& out : outputs_)
        if (out.exists && out.device == f.device && out.inode == f.inode)
            throw Error(named(out.option, out.path) + ": is the same file as the input " + named(option, path) +
                        "; refusing to overwrite an input");
    inputs_.push_back(std::move(f));
}

void OutputSet::add_output(File f) {
    for (const File& in : inputs_)
        if (f.exists && in.device == f.device && in.inode == f.inode)
            throw Error(named(f.option, f.path) + ": is the same file as the input " + named(in.option, in.path) +
                        "; refusing to overwrite an input");
    for (const File& out : outputs_) {
        const bool same_inode = f.exists && out.exists && out.device == f.device && out.inode == f.inode;
        if (same_inode || (out.folder == f.folder && out.name == f.name))
            throw Error(named(f.option, f.path) + ": is the same file as the output " + named(out.option, out.path));
    }
    outputs_.push_back(std::move(f));
}

void OutputSet::output(const std::string& path, const std::string& option) { add_file(path, option, true); }

void OutputSet::live_output(const std::string& path, const std::string& option) { add_file(path, option, false); }

void OutputSet::add_file(const std::string& path, const std::string& option, bool staged) {
    const std::string name = fs::path(path).filename().string();
    if (name.empty() || name == "." || name == "..") throw Error(named(option, path) + ": names a folder, not a file");
    File f = resolve(path, option, staged);  // a staged file's folder must be there to stage in
    struct stat st {};
    if (f.exists && ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
        throw Error(named(option, path) + ": exists and is " + kind_of(st.st_mode) +
                    ", not a regular file; refusing to replace it");
    f.staged = staged;
    add_output(std::move(f));
}

void OutputSet::output_folder(const std::string& path, const std::string& option) {
    File f = resolve(path, option, false);
    struct stat st {};
    if (f.exists && ::stat(path.c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
        throw Error(named(option, path) + ": exists and is " + kind_of(st.st_mode) + ", not a folder");
    for (const File& in : inputs_)
        if (f.exists && in.device == f.device && in.inode == f.inode)
            throw Error(named(option, path) + ": is the input " + named(in.option, in.path) +
                        "; refusing to write into an input");
    f.folder_kind = true;
    add_output(std::move(f));
}

bool OutputSet::is_output_folder(const std::string& folder) const {
    for (const File& out : outputs_)
        if (out.folder_kind && (fs::path(out.folder) / out.name).string() == folder) return true;
    return false;
}

int OutputSet::staging_of(const File& f) const {
    for (std::size_t i = 0; i < staging_folder_.size(); ++i)
        if (staging_folder_[i] == f.folder) return static_cast<int>(i);
    return -1;
}

std::string OutputSet::stage(const std::string& path) {
    const File* f = nullptr;
    for (const File& out : outputs_)
        if (out.staged && out.path == path) f = &out;
    if (!f) throw Error(path + ": written but not declared as an output of this command");
    int staging = staging_of(*f);
    if (staging < 0) {
        if (!holding_) holding_ = hold_signals() | 1u << kHeldCount;  // the high bit: asked once
        const std::string dir = (fs::path(f->folder) / (".videt-" + std::to_string(::getpid()) + "-" +
                                                         std::to_string(staging_.size()) + ".part"))
                                    .string();
        if (::mkdir(dir.c_str(), 0777) != 0)
            throw Error(named(f->option, f->path) + ": cannot write in " + f->folder + ": " + std::strerror(errno));
        staging_.push_back(dir);
        staging_folder_.push_back(f->folder);
        staging = static_cast<int>(staging_.size() - 1);
    }
    return (fs::path(staging_[staging]) / f->name).string();
}

void OutputSet::commit() {
    if (g_held_signal) {  // interrupted while writing: nothing is committed, the signal ends the process
        discard();
        throw Error("interrupted; nothing written");
    }
    // Every staged file is a declared output, and every target is still absent or a regular file.
    for (std::size_t i = 0; i < staging_.size(); ++i) {
        std::error_code ec;
        for (const fs::directory_entry& entry : fs::directory_iterator(staging_[i], ec)) {
            bool declared = false;
            for (const File& out : outputs_)
                declared |= out.staged && out.folder == staging_folder_[i] && out.name == entry.path().filename().string();
            if (!declared)
                throw Error((fs::path(staging_folder_[i]) / entry.path().filename()).string() +
                            ": written but not declared as an output of this command; nothing committed");
        }
    }
    struct stat st {};
    for (const File& out : outputs_)
        if (out.staged && ::stat(out.path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
            throw Error(named(out.option, out.path) + ": has become " + kind_of(st.st_mode) + "; nothing committed");
    for (const File& out : outputs_) {
        const int staging = out.staged ? staging_of(out) : -1;
        if (staging < 0) continue;
        const std::string staged = (fs::path(staging_[staging]) / out.name).string();
        if (::lstat(staged.c_str(), &st) != 0) continue;  // a companion this run did not need
        if (std::rename(staged.c_str(), out.path.c_str()) != 0)
            throw Error(named(out.option, out.path) + ": cannot rename into place: " + std::strerror(errno));
    }
    discard();
}

void OutputSet::discard() noexcept {
    for (const std::string& dir : staging_) {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
    staging_.clear();
    staging_folder_.clear();
    const unsigned taken = holding_ & ((1u << kHeldCount) - 1);
    holding_ = 0;
    release_signals(taken);
}

}  // namespace videt
