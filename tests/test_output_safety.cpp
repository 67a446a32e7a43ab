// Outputs never destroy (README "Outputs never destroy"), from the outside: every command refuses
// an output that is one of its inputs or another of its outputs, whatever the spelling, an output
// that is not a regular file, and an output in a missing folder — one line on stderr naming the
// option and the file, a non-zero exit, and the folder exactly as it was (inputs byte-identical,
// no output, no staging folder or `.part` file). A command's outputs appear together or not at
// all. SIGINT and SIGTERM end `videt explore` and `videt demo` early with whole outputs, the
// summary and exit 130.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "cli_runner.hpp"
#include "scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using videt::test::CliResult;
using videt::test::data_path;
using videt::test::read_text;
using videt::test::Child;
using videt::test::wait_until;
using videt::test::whole_rows;

// Every entry under `dir`, by relative path: a regular file's bytes, or what else it is.
std::map<std::string, std::string> contents(const fs::path& dir) {
    std::map<std::string, std::string> all;
    for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) {
        const std::string rel = fs::relative(it->path(), dir).string();
        if (it->is_symlink()) {
            all[rel] = "symlink to " + fs::read_symlink(it->path()).string();
            it.disable_recursion_pending();
        } else if (it->is_regular_file()) {
            all[rel] = read_text(it->path());
        } else {
            all[rel] = it->is_directory() ? "folder" : it->is_fifo() ? "fifo" : "other";
        }
    }
    return all;
}

// What changed from `before` to `after`, by path ("" when nothing): the maps themselves are not
// printed, since GoogleTest's line diff of megabytes of image bytes takes gigabytes.
std::string changes(const std::map<std::string, std::string>& before, const std::map<std::string, std::string>& after) {
    std::string out;
    for (const auto& [path, bytes] : after) {
        const auto it = before.find(path);
        if (it == before.end()) out += " added " + path + ";";
        else if (it->second != bytes) out += " changed " + path + ";";
    }
    for (const auto& [path, bytes] : before)
        if (!after.count(path)) out += " removed " + path + ";";
    return out;
}

// Paths under `dir` that are staging folders or temporary files.
std::vector<std::string> part_files(const fs::path& dir) {
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.path().filename().string().find(".part") != std::string::npos) found.push_back(e.path().string());
    return found;
}

// A scratch folder with copies of the inputs (work/), the captured stdout and stderr beside it.
class Work {
public:
    Work() {
        fs::create_directory(work());
        for (const char* name : {"left.png", "right.png"})
            fs::copy_file(data_path(std::string("stereo/tsukuba/") + name), work() / name);
        fs::copy_file(data_path("stereo/teddy/gt.png"), work() / "gt.png");
        fs::copy_file(data_path("stereo/teddy/left.png"), work() / "teddy_left.png");
    }
    fs::path work() const { return scratch_.path() / "work"; }
    std::string file(const std::string& name) const { return (work() / name).string(); }
    // Runs videt in work/ (so that relative spellings mean files there); killed after 120 s, so
    // that a regression that opens a FIFO (and waits for a reader forever) fails instead of hanging.
    CliResult videt(const std::string& args) const {
        return videt::test::run_program("cd " + work().string() + " && timeout -s KILL 120 " VIDET_CLI, args,
                                        scratch_.path());
    }
    // Runs `args`, which must be refused naming `option` and `file` (and saying `why`), and leave
    // work/ as it was.
    void expect_refused(const std::string& args, const std::string& option, const std::string& file,
                        const std::string& why = "") const {
        const auto before = contents(work());
        const CliResult r = videt(args);
        EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.err;
        EXPECT_EQ(r.err_lines(), 1) << args << "\n" << r.err;
        EXPECT_NE(r.err.find("videt: error: " + option + " " + file + ": " + why), std::string::npos)
            << args << "\n" << r.err;
        EXPECT_EQ(changes(before, contents(work())), "") << args;
        EXPECT_EQ(part_files(work()), std::vector<std::string>{}) << args;
    }

private:
    ScratchDir scratch_;
};

const std::string kStereo = "stereo left.png right.png --max-disparity 15 ";
const std::string kRelief = "relief gt.png --disparity-scale 4 --step 4 ";
const std::string kExplore = "explore gt.png --disparity-scale 4 --seconds 0.2 ";

// A node of /dev/full's device (1:7) in the folder, so that a regression replaces this one and not
// the system's; /dev/full itself where the test may not make device nodes (then it cannot
// replace /dev/full either).
std::string full_device(const Work& w) {
    const std::string node = w.file("full");
    if (::mknod(node.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0) return "full";
    EXPECT_NE(::geteuid(), 0u) << "root, but mknod failed";
    return "/dev/full";
}

TEST(OutputSafety, StereoRefusesAnOutputThatIsAnInputBySameOrOtherSpelling) {
    Work w;
    fs::create_directory(w.work() / "sub");
    fs::create_symlink("left.png", w.work() / "link.png");
    const std::string input = "is the same file as the input ";
    w.expect_refused(kStereo + "-o left.png", "-o", "left.png", input + "LEFT left.png");
    w.expect_refused(kStereo + "-o d.pfm --preview ./right.png", "--preview", "./right.png", input + "RIGHT right.png");
    w.expect_refused(kStereo + "-o d.pfm --preview-color sub/../left.png", "--preview-color", "sub/../left.png",
                     input + "LEFT");
    w.expect_refused(kStereo + "-o d.pfm --reasons link.png", "--reasons", "link.png", input + "LEFT");
    w.expect_refused(kStereo + "-o d.pfm --semi-dense " + w.file("right.png"), "--semi-dense", w.file("right.png"),
                     input + "RIGHT");
    // The texture an OBJ writes beside itself (<stem>_texture.png) is an output too.
    fs::copy_file(w.work() / "left.png", w.work() / "m_texture.png");
    w.expect_refused("stereo m_texture.png right.png --max-disparity 15 -o d.pfm --relief m.obj", "--relief",
                     "m_texture.png", input + "LEFT");
}

TEST(OutputSafety, StereoRefusesTwoOutputsOnOneFile) {
    Work w;
    fs::create_directory_symlink(".", w.work() / "here");
    const std::string output = "is the same file as the output ";
    w.expect_refused(kStereo + "-o d.pfm --semi-dense d.pfm", "--semi-dense", "d.pfm", output + "-o d.pfm");
    w.expect_refused(kStereo + "-o d.pfm --semi-dense ./d.pfm", "--semi-dense", "./d.pfm", output + "-o d.pfm");
    w.expect_refused(kStereo + "-o d.pfm --semi-dense here/d.pfm", "--semi-dense", "here/d.pfm", output + "-o d.pfm");
    w.expect_refused(kStereo + "-o d.pfm --preview p.png --reasons p.png", "--reasons", "p.png", output + "--preview p.png");
    std::ofstream(w.file("old.pfm")) << "an earlier map";
    fs::create_symlink("old.pfm", w.work() / "old_link.pfm");
    w.expect_refused(kStereo + "-o old.pfm --semi-dense old_link.pfm", "--semi-dense", "old_link.pfm", output + "-o old.pfm");
}

TEST(OutputSafety, StereoRefusesOutputsThatAreNotRegularFiles) {
    Work w;
    const std::string full = full_device(w);
    ASSERT_EQ(::mkfifo(w.file("fifo.pfm").c_str(), 0600), 0);
    fs::create_directory(w.work() / "folder.png");
    w.expect_refused(kStereo + "-o " + full, "-o", full, "exists and is a character device, not a regular file");
    w.expect_refused(kStereo + "-o d.pfm --semi-dense fifo.pfm", "--semi-dense", "fifo.pfm", "exists and is a FIFO");
    w.expect_refused(kStereo + "-o d.pfm --preview folder.png", "--preview", "folder.png", "exists and is a folder");
    struct stat st {};
    ASSERT_EQ(::stat("/dev/full", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST(OutputSafety, ALaterOutputInAMissingFolderWritesNothing) {
    Work w;
    // Refused before any work, as the folder it is.
    w.expect_refused(kStereo + "-o d.pfm --semi-dense s.pfm --preview no/dir/p.png", "--preview", "no/dir/p.png",
                     "the folder no/dir does not exist");
    w.expect_refused(kRelief + "-o m.ply --render no/dir/v.png", "--render", "no/dir/v.png",
                     "the folder no/dir does not exist");
    w.expect_refused(kExplore + "--trace t.csv --plot t.svg --export-relief no/m.ply", "--export-relief", "no/m.ply",
                     "the folder no does not exist");
}

TEST(OutputSafety, ALaterOutputThatFailsWhileWritingLeavesNoEarlierOne) {
    // /proc exists but nothing can be created in it: the preview fails after the map is written.
    Work w;
    const auto before = contents(w.work());
    const CliResult r = w.videt(kStereo + "-o d.pfm --semi-dense s.pfm --preview /proc/videt-p.png");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("--preview /proc/videt-p.png: cannot write in /proc"), std::string::npos) << r.err;
    EXPECT_EQ(changes(before, contents(w.work())), "");
    EXPECT_FALSE(fs::exists("/proc/videt-p.png"));
}

TEST(OutputSafety, StereoWritesAllItsOutputsTogether) {
    Work w;
    const std::string left = read_text(w.file("left.png"));
    const CliResult r = w.videt(kStereo + "-o d.pfm --semi-dense s.pfm --preview p.png --relief m.obj");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* name : {"d.pfm", "s.pfm", "p.png", "m.obj", "m.mtl", "m_texture.png"})
        EXPECT_TRUE(fs::is_regular_file(w.work() / name)) << name;
    EXPECT_TRUE(read_text(w.file("left.png")) == left) << "the input changed";
    EXPECT_EQ(part_files(w.work()), std::vector<std::string>{});
}

TEST(OutputSafety, ReliefRefusesOutputsOnItsInputsOrOnEachOther) {
    Work w;
    w.expect_refused(kRelief + "--render gt.png", "--render", "gt.png");
    w.expect_refused(kRelief + "-o m.ply --render ./m.ply", "--render", "./m.ply");
    w.expect_refused(kRelief + "-o m.obj --render m.mtl", "--render", "m.mtl");  // the OBJ's material file
    w.expect_refused(kRelief + "--texture teddy_left.png -o teddy_left.wrl --render teddy_left_texture.png", "--render",
                     "teddy_left_texture.png");
    fs::copy_file(w.work() / "teddy_left.png", w.work() / "m_texture.png");
    w.expect_refused(kRelief + "--texture m_texture.png -o m.obj", "-o", "m_texture.png");
    ASSERT_EQ(::mkfifo(w.file("v.png").c_str(), 0600), 0);
    w.expect_refused(kRelief + "-o m.ply --render v.png", "--render", "v.png");
}

TEST(OutputSafety, ExploreRefusesOutputsOnItsInputsOrOnEachOther) {
    Work w;
    std::ofstream(w.file("path.txt")) << "20 20\n60 20\n60 60\n";
    std::ofstream(w.file("device.json")) << R"({"base": "three-wire"})";
    w.expect_refused(kExplore + "--trace gt.png", "--trace", "gt.png");
    w.expect_refused(kExplore + "--trace t.csv --plot t.csv", "--plot", "t.csv");
    w.expect_refused(kExplore + "--trace t.ply --export-relief ./t.ply", "--export-relief", "./t.ply");
    w.expect_refused(kExplore + "--path path.txt --trace t.csv --plot path.txt", "--plot", "path.txt");
    w.expect_refused(kExplore + "--device device.json --trace device.json", "--trace", "device.json");
    const std::string full = full_device(w);
    w.expect_refused(kExplore + "--trace " + full, "--trace", full);
    ASSERT_EQ(::mkfifo(w.file("t.svg").c_str(), 0600), 0);
    w.expect_refused(kExplore + "--trace t.csv --plot t.svg", "--plot", "t.svg");
}

TEST(OutputSafety, RunAndDemoRefuseARecordingFolderThatIsAFileOrAnInput) {
    Work w;
    fs::create_directory(w.work() / "pairs_l");
    fs::create_directory(w.work() / "pairs_r");
    fs::copy_file(w.work() / "left.png", w.work() / "pairs_l/0.png");
    fs::copy_file(w.work() / "right.png", w.work() / "pairs_r/0.png");
    const std::string run = "run --simulated --seconds 0.1 --max-disparity 15 ";
    w.expect_refused(run + "--source pairs:pairs_l,pairs_r --record pairs_l", "--record", "pairs_l");
    w.expect_refused(run + "--source synthetic:person --record left.png", "--record", "left.png");
    fs::create_directory(w.work() / "rec");
    ASSERT_EQ(::mkfifo(w.file("rec/trace.csv").c_str(), 0600), 0);
    w.expect_refused(run + "--source synthetic:person --record rec", "--record", "rec/trace.csv");
    fs::create_symlink("../path.txt", w.work() / "rec/frames.csv");
    std::ofstream(w.file("path.txt")) << "20 20\n60 20\n";
    w.expect_refused(run + "--source synthetic:person --path path.txt --record rec", "--record", "rec/frames.csv");
    // The demo checks its folder and every file it will write there before it runs.
    w.expect_refused("demo --seconds 1 --out left.png", "--out", "left.png");
    fs::create_directory(w.work() / "demo");
    fs::create_directory(w.work() / "demo/relief.wrl");
    w.expect_refused("demo --seconds 1 --out demo", "--out", "demo/relief.wrl");
}

// ---- signals ----

class SignalsTest : public ::testing::TestWithParam<int> {};

TEST_P(SignalsTest, ExploreStopsEarlyAndCommitsWholeOutputs) {
    Work w;
    const bool json = GetParam() == SIGTERM;  // one run reads the JSON summary, the other the text one
    std::vector<std::string> args{"explore", "gt.png", "--disparity-scale", "4", "--seconds", "86400", "--trace",
                                  "t.csv",   "--plot", "t.svg",            "--export-relief", "m.ply"};
    if (json) args.push_back("--json");
    Child child(w.work(), args);
    // Running: the staged trace holds rows.
    ASSERT_TRUE(wait_until(child, [&] {
        for (const std::string& p : part_files(w.work()))
            if (fs::is_regular_file(p) && fs::file_size(p) > 100000) return true;
        return false;
    })) << child.err();
    child.signal(GetParam());
    const int code = child.wait();
    ASSERT_EQ(code, 130) << child.err();
    EXPECT_EQ(part_files(w.work()), std::vector<std::string>{});
    const long long rows = whole_rows(w.file("t.csv"));
    EXPECT_GT(rows, 0);
    EXPECT_NE(read_text(w.file("t.svg")).find("</svg>"), std::string::npos);
    EXPECT_EQ(read_text(w.file("m.ply")).rfind("ply\n", 0), 0u);
    const std::string err = child.err();
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find("videt explore: interrupted after " + std::to_string(rows) + " ticks"), std::string::npos) << err;
    if (json) {
        const nlohmann::json j = nlohmann::json::parse(child.out());
        EXPECT_EQ(j["ticks"].get<long long>(), rows);
        EXPECT_TRUE(j["interrupted"].get<bool>());
    } else {
        EXPECT_EQ(child.out().rfind("videt explore: gt.png on ", 0), 0u) << child.out();
        EXPECT_NE(child.out().find(", " + std::to_string(rows) + " ticks"), std::string::npos) << child.out();
    }
}

TEST_P(SignalsTest, DemoStopsEarlyWithTheRecordingAndThePicturesOfTheLastFrame) {
    Work w;
    Child child(w.work(), {"demo", "--seconds", "600", "--out", "demo"});
    // Running, with at least one frame done (a relief to draw).
    ASSERT_TRUE(wait_until(child, [&] { return whole_rows(w.file("demo/frames.csv")) >= 1; })) << child.err();
    child.signal(GetParam());
    const int code = child.wait();
    ASSERT_EQ(code, 130) << child.err();
    EXPECT_EQ(part_files(w.work()), std::vector<std::string>{});
    const fs::path demo = w.work() / "demo";
    for (const char* name : {"left.png", "disparity.png", "disparity_color.png", "ground_truth.png", "relief.wrl",
                             "relief_texture.png", "relief.png", "trace.svg", "frames.csv", "trace.csv", "metrics.json"})
        EXPECT_TRUE(fs::is_regular_file(demo / name)) << name;
    const nlohmann::json metrics = nlohmann::json::parse(read_text(demo / "metrics.json"));
    EXPECT_EQ(metrics["end_reason"], "interrupted");
    EXPECT_EQ(whole_rows((demo / "trace.csv").string()), metrics["trace_rows"].get<long long>());
    EXPECT_EQ(whole_rows((demo / "frames.csv").string()), metrics["frames"].get<long long>());
    EXPECT_EQ(child.out().rfind("videt demo: ", 0), 0u) << child.out();
    const std::string err = child.err();
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find("videt demo: interrupted after"), std::string::npos) << err;
}

INSTANTIATE_TEST_SUITE_P(OutputSafety, SignalsTest, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& info) { return info.param == SIGINT ? "Sigint" : "Sigterm"; });

}  // namespace
