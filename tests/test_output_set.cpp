// OutputSet (src/image/output_set.hpp) on its own: what a declaration refuses, that staged files
// appear only on commit() and all together, that an exception or a signal while they are written
// leaves the folder as it was, and that a file nobody declared is never committed.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include "cli_runner.hpp"
#include "image/output_set.hpp"
#include "scratch_dir.hpp"
#include "videt/error.hpp"

namespace {

namespace fs = std::filesystem;
using videt::OutputSet;
using videt::test::read_text;

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// Every entry under `dir`, by relative path: a regular file's bytes, or what else it is.
std::map<std::string, std::string> contents(const fs::path& dir) {
    std::map<std::string, std::string> all;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        const std::string rel = fs::relative(e.path(), dir).string();
        if (e.is_symlink()) all[rel] = "symlink to " + fs::read_symlink(e.path()).string();
        else if (e.is_regular_file()) all[rel] = read_text(e.path());
        else all[rel] = e.is_directory() ? "folder" : "other";
    }
    return all;
}

// The message of the videt::Error that `declare` throws ("" when none).
template <class F>
std::string refusal(F declare) {
    try {
        declare();
    } catch (const videt::Error& e) {
        return e.what();
    }
    return "";
}

TEST(OutputSet, AnOutputThatIsAnInputIsRefusedWhateverItsSpelling) {
    ScratchDir dir;
    write_text(dir.file("in.txt"), "input");
    fs::create_directory(dir.path() / "sub");
    fs::create_symlink(dir.file("in.txt"), dir.file("link.txt"));
    for (const std::string& spelling : {dir.file("in.txt"), dir.file("./in.txt"), dir.file("sub/../in.txt"),
                                        dir.file("link.txt")}) {
        OutputSet files;
        files.input(dir.file("in.txt"), "LEFT");
        const std::string why = refusal([&] { files.output(spelling, "-o"); });
        EXPECT_NE(why.find("-o " + spelling + ": is the same file as the input LEFT"), std::string::npos) << why;
    }
    // Declared the other way round (output first), the same.
    OutputSet files;
    files.output(dir.file("link.txt"), "-o");
    EXPECT_NE(refusal([&] { files.input(dir.file("in.txt"), "LEFT"); }).find("is the same file as the input"),
              std::string::npos);
}

TEST(OutputSet, TwoOutputsOnOneFileAreRefusedAlsoBeforeItExists) {
    ScratchDir dir;
    fs::create_directory(dir.path() / "sub");
    fs::create_directory_symlink(dir.path(), dir.path() / "here");  // here/ is the scratch folder itself
    for (const std::string& second : {dir.file("out.pfm"), dir.file("./out.pfm"), dir.file("sub/../out.pfm"),
                                      dir.file("here/out.pfm")}) {
        OutputSet files;
        files.output(dir.file("out.pfm"), "-o");
        const std::string why = refusal([&] { files.output(second, "--semi-dense"); });
        EXPECT_NE(why.find("--semi-dense " + second + ": is the same file as the output -o"), std::string::npos) << why;
    }
    EXPECT_FALSE(fs::exists(dir.path() / "out.pfm"));
}

TEST(OutputSet, AnOutputThatIsNotARegularFileOrHasNoFolderIsRefused) {
    ScratchDir dir;
    ASSERT_EQ(::mkfifo(dir.file("fifo").c_str(), 0600), 0);
    fs::create_directory(dir.path() / "folder");
    const std::pair<std::string, std::string> cases[] = {
        {dir.file("fifo"), "exists and is a FIFO, not a regular file"},
        {dir.file("folder"), "exists and is a folder, not a regular file"},
        {dir.file("folder/"), "names a folder, not a file"},
        {"/dev/null", "exists and is a character device, not a regular file"},
        {dir.file("missing/p.png"), "the folder " + dir.file("missing") + " does not exist"},
    };
    for (const auto& [output, why] : cases) {
        const std::string path = output;  // a lambda may not capture a structured binding (clang 14)
        OutputSet files;
        const std::string message = refusal([&] { files.output(path, "--preview"); });
        EXPECT_EQ(message, "--preview " + path + ": " + why + (why.rfind("exists", 0) == 0 ? "; refusing to replace it" : ""))
            << message;
    }
    EXPECT_TRUE(fs::is_fifo(dir.path() / "fifo"));
}

TEST(OutputSet, StagedFilesAppearOnlyOnCommitAndAllTogether) {
    ScratchDir dir;
    write_text(dir.file("a.txt"), "old a");
    fs::create_directory(dir.path() / "sub");
    OutputSet files;
    files.output(dir.file("a.txt"), "-o");
    files.output(dir.file("sub/b.txt"), "--other");
    files.output(dir.file("sub/b.mtl"), "--other");  // a companion this run does not write
    write_text(files.stage(dir.file("a.txt")), "new a");
    write_text(files.stage(dir.file("sub/b.txt")), "new b");
    EXPECT_EQ(read_text(dir.file("a.txt")), "old a");
    EXPECT_FALSE(fs::exists(dir.path() / "sub/b.txt"));
    files.commit();
    EXPECT_EQ(contents(dir.path()),
              (std::map<std::string, std::string>{{"a.txt", "new a"}, {"sub", "folder"}, {"sub/b.txt", "new b"}}));
}

TEST(OutputSet, AFailureWhileWritingLeavesTheFolderAsItWas) {
    ScratchDir dir;
    write_text(dir.file("a.txt"), "old a");
    const auto before = contents(dir.path());
    try {
        OutputSet files;
        files.output(dir.file("a.txt"), "-o");
        files.output(dir.file("b.txt"), "--other");
        write_text(files.stage(dir.file("a.txt")), "new a");
        write_text(files.stage(dir.file("b.txt")), "half of b");
        throw std::runtime_error("the second writer failed");
    } catch (const std::runtime_error&) {
    }
    EXPECT_EQ(contents(dir.path()), before);
}

TEST(OutputSet, AFileNobodyDeclaredIsNeverCommitted) {
    ScratchDir dir;
    {
        OutputSet files;
        files.output(dir.file("a.txt"), "-o");
        const std::string staged = files.stage(dir.file("a.txt"));
        write_text(staged, "a");
        write_text((fs::path(staged).parent_path() / "stray.txt").string(), "a writer's extra file");
        const std::string why = refusal([&] { files.commit(); });
        EXPECT_NE(why.find("stray.txt: written but not declared as an output"), std::string::npos) << why;
        EXPECT_NE(refusal([&] { files.stage(dir.file("other.txt")); }).find("not declared"), std::string::npos);
    }
    EXPECT_TRUE(contents(dir.path()).empty());
}

// In a child: stage two files, receive `signal` (default action) while they are written, then
// try to commit. The signal is held until the set has removed its files, then ends the child.
TEST(OutputSet, ASignalWhileWritingEndsTheProcessWithNothingCommitted) {
    for (const int sig : {SIGINT, SIGTERM}) {
        ScratchDir dir;
        write_text(dir.file("a.txt"), "old a");
        const auto before = contents(dir.path());
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            ::signal(sig, SIG_DFL);
            OutputSet files;
            files.output(dir.file("a.txt"), "-o");
            files.output(dir.file("b.txt"), "--other");
            write_text(files.stage(dir.file("a.txt")), "new a");
            ::raise(sig);  // held: the child goes on
            write_text(files.stage(dir.file("b.txt")), "new b");
            try {
                files.commit();  // removes the staged files and delivers the signal
            } catch (...) {
            }
            ::_exit(0);  // reached only if the signal was lost
        }
        int status = 0;
        ASSERT_EQ(::waitpid(child, &status, 0), child);
        ASSERT_TRUE(WIFSIGNALED(status)) << "status " << status;
        EXPECT_EQ(WTERMSIG(status), sig);
        EXPECT_EQ(contents(dir.path()), before);
    }
}

}  // namespace
