#pragma once
// A child process running the `videt` command (fork and exec, no shell: its exit status and the
// signals sent to it are its own), polling for it with a bound, and the whole rows of a CSV it
// writes. For the tests that stop a command with a signal.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace videt::test {

// A child process running videt in `dir` with its output in files there; killed if still alive
// when the test ends.
class Child {
public:
    Child(const std::filesystem::path& dir, const std::vector<std::string>& args)
        : out_(dir / "child_out.txt"), err_(dir / "child_err.txt") {
        pid_ = ::fork();
        if (pid_ != 0) return;
        ::signal(SIGINT, SIG_DFL);  // a background shell may have left them ignored
        ::signal(SIGTERM, SIG_DFL);
        sigset_t none;
        sigemptyset(&none);
        ::sigprocmask(SIG_SETMASK, &none, nullptr);
        if (::chdir(dir.c_str()) != 0) ::_exit(126);
        const int in = ::open("/dev/null", O_RDONLY);
        const int out = ::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int err = ::open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(in, 0);
        ::dup2(out, 1);
        ::dup2(err, 2);
        std::vector<char*> argv{const_cast<char*>(VIDET_CLI)};
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(VIDET_CLI, argv.data());
        ::_exit(127);
    }
    ~Child() {
        if (pid_ > 0 && !reaped_) {
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
        }
    }
    bool running() const { return pid_ > 0 && ::waitpid(pid_, nullptr, WNOHANG) == 0; }
    void signal(int sig) const { ::kill(pid_, sig); }
    // The exit code (1000 + the signal when one ended it), -1 when it is still running after ~120 s.
    int wait() {
        for (int i = 0; i < 6000; ++i) {
            int status = 0;
            if (::waitpid(pid_, &status, WNOHANG) == pid_) {
                reaped_ = true;
                return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
            }
            ::usleep(20000);
        }
        return -1;
    }
    std::string out() const { return read_text(out_); }
    std::string err() const { return read_text(err_); }

private:
    std::filesystem::path out_, err_;
    pid_t pid_ = -1;
    bool reaped_ = false;
};

// Polls (every 20 ms, at most ~120 s) until `ready` holds or the child has ended.
template <class F>
bool wait_until(const Child& child, F ready) {
    for (int i = 0; i < 6000; ++i) {
        if (ready()) return true;
        if (!child.running()) return false;
        ::usleep(20000);
    }
    return false;
}

// The data rows of a CSV (after its header), each checked to have the header's column count.
inline long long whole_rows(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    if (!std::getline(in, line)) return -1;
    const auto columns = std::count(line.begin(), line.end(), ',');
    long long rows = 0;
    while (std::getline(in, line)) {
        if (std::count(line.begin(), line.end(), ',') != columns) return -2;
        ++rows;
    }
    return rows;
}

}  // namespace videt::test
