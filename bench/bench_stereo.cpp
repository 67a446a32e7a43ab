// bench_stereo: videt's full VSA against OpenCV StereoBM (9x9, 15x15) and StereoSGBM (3x3), in
// one process, on the same synthetic textured pairs, with the same thread counts, the methods
// timed in interleaved rounds (a burst of frames each, the first untimed).
// Prints per configuration: time per frame (median), frames per second, pixel-disparities per
// second and the speed ratio to StereoBM 9x9; optionally writes JSON and an SVG plot of time per
// frame against resolution.
//
//   bench_stereo [--repeat N] [--threads-all N] [--json FILE] [--plot FILE.svg] [--quick] [--levels]
//                [--simd scalar|sse2|avx2|avx512|best]
// --levels: instead, VSA at 640x480/64 on one thread with each SIMD level the CPU has.
// --simd: the VSA's kernels at that level (default: the best the CPU has).
// Every table and JSON names the CPU: its name, vendor, family and model (CPUID), and the level.
// Options are read by CLI11, as the `videt` command's: a bad one is refused in one line on
// stderr (exit 2) before anything is timed.
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <cpuid.h>

#include <nlohmann/json.hpp>

#include "stereo_options.hpp"  // apps/: --simd as the videt command reads it
#include "videt/simd.hpp"
#include "videt/stereo/matcher.hpp"
#include "videt/synthetic.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Config {
    int width, height, disparities;  // search 0 .. disparities - 1
};

struct Measurement {
    std::string method;
    Config config;
    int threads;
    double ms_median, ms_min;
    std::map<std::string, double> stage_ms;  // VSA only
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string cpu_name() {
    std::ifstream f("/proc/cpuinfo");
    std::string line;
    while (std::getline(f, line))
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown CPU";
}

// The CPU as CPUID leaf 0 and 1 give it: vendor ("GenuineIntel", "AuthenticAMD"), and family and
// model as the kernel's /proc/cpuinfo and the vendors' manuals number them (the extended family
// added where the base family is 15, the extended model prefixed where it is 6 or 15).
struct CpuId {
    std::string vendor = "unknown";
    int family = 0, model = 0, stepping = 0;
};
CpuId cpu_id() {
    CpuId id;
    unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
    if (!__get_cpuid(0, &eax, &ebx, &ecx, &edx)) return id;
    char vendor[13] = {};
    std::memcpy(vendor, &ebx, 4);
    std::memcpy(vendor + 4, &edx, 4);
    std::memcpy(vendor + 8, &ecx, 4);
    id.vendor = vendor;
    if (!__get_cpuid(1, &eax, &ebx, &ecx, &edx)) return id;
    const int base_family = (eax >> 8) & 0xF, base_model = (eax >> 4) & 0xF;
    id.family = base_family == 0xF ? base_family + static_cast<int>((eax >> 20) & 0xFF) : base_family;
    id.model = base_family == 0x6 || base_family == 0xF ? static_cast<int>(((eax >> 16) & 0xF) << 4) + base_model : base_model;
    id.stepping = static_cast<int>(eax & 0xF);
    return id;
}
// "AMD EPYC (AuthenticAMD, family 26, model 2)": what every table's first line says.
std::string cpu_line() {
    const CpuId id = cpu_id();
    return cpu_name() + " (" + id.vendor + ", family " + std::to_string(id.family) + ", model " + std::to_string(id.model) + ")";
}

void write_plot(const std::string& path, const std::vector<Measurement>& all, const std::vector<Config>& configs,
                const std::vector<int>& thread_counts) {
    // Log-log axes: x = pixels per frame, y = ms per frame.
    const double W = 760, H = 480, left = 70, right = 200, top = 40, bottom = 60;
    double ymin = 1e9, ymax = 0;
    for (const auto& m : all) {
        ymin = std::min(ymin, m.ms_median);
        ymax = std::max(ymax, m.ms_median);
    }
    const double ly0 = std::floor(std::log10(ymin)), ly1 = std::ceil(std::log10(ymax));
    const double px0 = std::log10(double(configs.front().width) * configs.front().height) - 0.1;
    const double px1 = std::log10(double(configs.back().width) * configs.back().height) + 0.1;
    auto X = [&](double pixels) { return left + (std::log10(pixels) - px0) / (px1 - px0) * (W - left - right); };
    auto Y = [&](double ms) { return H - bottom - (std::log10(ms) - ly0) / (ly1 - ly0) * (H - top - bottom); };
    std::string svg = "<svg xmlns='http://www.w3.org/2000/svg' width='" + std::to_string(int(W)) + "' height='" +
                      std::to_string(int(H)) + "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
    svg += "<text x='" + std::to_string(int(left)) + "' y='22' font-size='15'>Time per frame against resolution (" +
           cpu_line() + ")</text>\n";
    for (double e = ly0; e <= ly1; e += 1) {
        for (double m : {1.0, 2.0, 5.0}) {
            const double v = m * std::pow(10.0, e);
            if (std::log10(v) > ly1 + 1e-9) continue;
            const double y = Y(v);
            svg += "<line x1='" + std::to_string(left) + "' x2='" + std::to_string(W - right) + "' y1='" + std::to_string(y) +
                   "' y2='" + std::to_string(y) + "' stroke='#ddd'/>\n<text x='" + std::to_string(left - 8) + "' y='" +
                   std::to_string(y + 4) + "' text-anchor='end'>" + (v < 1 ? std::to_string(v).substr(0, 3) : std::to_string(int(v))) +
                   " ms</text>\n";
        }
    }
    for (const auto& c : configs) {
        const double x = X(double(c.width) * c.height);
        svg += "<line x1='" + std::to_string(x) + "' x2='" + std::to_string(x) + "' y1='" + std::to_string(top) + "' y2='" +
               std::to_string(H - bottom) + "' stroke='#eee'/>\n<text x='" + std::to_string(x) + "' y='" +
               std::to_string(H - bottom + 18) + "' text-anchor='middle'>" + std::to_string(c.width) + "x" +
               std::to_string(c.height) + "/" + std::to_string(c.disparities) + "</text>\n";
    }
    const std::map<std::string, std::string> colours{{"videt VSA", "#d62728"},
                                                     {"StereoBM 9x9", "#1f77b4"},
                                                     {"StereoBM 15x15", "#17becf"},
                                                     {"StereoSGBM 3x3", "#2ca02c"}};
    int legend = 0;
    for (const auto& [method, colour] : colours) {
        for (int t : thread_counts) {
            std::string points;
            for (const auto& m : all)
                if (m.method == method && m.threads == t)
                    points += std::to_string(X(double(m.config.width) * m.config.height)) + "," +
                              std::to_string(Y(m.ms_median)) + " ";
            if (points.empty()) continue;
            const std::string dash = t == thread_counts.front() ? "" : " stroke-dasharray='6,4'";
            svg += "<polyline fill='none' stroke='" + colour + "' stroke-width='2'" + dash + " points='" + points + "'/>\n";
            const double ly = top + 20 + 18 * legend++;
            svg += "<line x1='" + std::to_string(W - right + 15) + "' x2='" + std::to_string(W - right + 45) + "' y1='" +
                   std::to_string(ly) + "' y2='" + std::to_string(ly) + "' stroke='" + colour + "' stroke-width='2'" + dash +
                   "/>\n<text x='" + std::to_string(W - right + 50) + "' y='" + std::to_string(ly + 4) + "'>" + method + ", " +
                   std::to_string(t) + " thr</text>\n";
        }
    }
    svg += "<text x='" + std::to_string((left + W - right) / 2) + "' y='" + std::to_string(H - 15) +
           "' text-anchor='middle'>image size / disparities (log pixels)</text>\n</svg>\n";
    std::ofstream(path) << svg;
}

// VSA at 640x480/64, one thread, every SIMD level the CPU has, in interleaved rounds.
int time_simd_levels(int repeat) {
    const videt::SyntheticFrame frame = videt::render_synthetic(videt::textured_planes_scene(640, 480, 63));
    videt::ThreadPool pool(1);
    struct Level {
        videt::SimdLevel level;
        std::unique_ptr<videt::stereo::StereoMatcher> matcher;
        std::vector<double> ms, match_ms;
    };
    std::vector<Level> levels;
    for (auto l : {videt::SimdLevel::scalar, videt::SimdLevel::sse2, videt::SimdLevel::avx2, videt::SimdLevel::avx512}) {
        if (!videt::simd_supported(l)) continue;
        videt::stereo::StereoParams p;
        p.max_disparity = 63;
        p.simd = l;
        levels.push_back({l, std::make_unique<videt::stereo::StereoMatcher>(p, 640, 480, pool), {}, {}});
    }
    videt::stereo::StereoResult result;
    for (auto& l : levels) l.matcher->compute(frame.left, frame.right, result);  // warm-up
    for (int round = 0; round < repeat; ++round)
        for (auto& l : levels) {
            const auto t0 = Clock::now();
            l.matcher->compute(frame.left, frame.right, result);
            l.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
            l.match_ms.push_back(result.stage_ms[static_cast<int>(videt::stereo::Stage::match)]);
        }
    std::printf("CPU: %s; VSA at 640x480/64, 1 thread\n%-8s %10s %10s %10s\n", cpu_line().c_str(), "level", "ms/frame",
                "match ms", "vs scalar");
    const double scalar = median(levels.front().ms);
    for (const auto& l : levels)
        std::printf("%-8s %10.2f %10.2f %9.1fx\n", videt::simd_name(l.level), median(l.ms), median(l.match_ms),
                    scalar / median(l.ms));
    return 0;
}

// What the command line asks for.
struct BenchOptions {
    int repeat = 30;
    int threads_all = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::string json_path, plot_path;
    bool quick = false, levels = false;
    videt::SimdLevel simd = videt::SimdLevel::best;
};

// One configuration at one thread count: the methods in interleaved rounds, a row each printed
// (and the VSA's stages), the measurements returned in the order printed.
std::vector<Measurement> time_methods(const Config& c, int threads, const BenchOptions& o) {
    const videt::SyntheticFrame frame =
        videt::render_synthetic(videt::textured_planes_scene(c.width, c.height, c.disparities - 1));
    const cv::Mat left(c.height, c.width, CV_8UC1, const_cast<std::uint8_t*>(frame.left.data()));
    const cv::Mat right(c.height, c.width, CV_8UC1, const_cast<std::uint8_t*>(frame.right.data()));
    cv::setNumThreads(threads);
    cv::Mat out;
    auto bm9 = cv::StereoBM::create(c.disparities, 9);
    auto bm15 = cv::StereoBM::create(c.disparities, 15);
    auto sgbm = cv::StereoSGBM::create(0, c.disparities, 3, 8 * 9, 32 * 9);
    videt::ThreadPool pool(threads);
    videt::stereo::StereoParams p;
    p.max_disparity = c.disparities - 1;
    p.simd = o.simd;
    videt::stereo::StereoMatcher matcher(p, c.width, c.height, pool);
    videt::stereo::StereoResult result;
    std::map<std::string, std::vector<double>> stages;
    struct Method {
        std::string name;
        std::function<void()> run;
        int every;  // timed on every `every`-th round (SGBM is slow)
    };
    std::vector<Method> methods{
        {"StereoBM 9x9", [&] { bm9->compute(left, right, out); }, 1},
        {"StereoBM 15x15", [&] { bm15->compute(left, right, out); }, 1},
        {"StereoSGBM 3x3", [&] { sgbm->compute(left, right, out); }, 5},
        {"videt VSA", [&] { matcher.compute(frame.left, frame.right, result); }, 1},
    };
    const std::size_t vsa_index = methods.size() - 1;
    auto record_stages = [&] {  // of the frames that are timed
        for (int s = 0; s < static_cast<int>(videt::stereo::Stage::count); ++s)
            stages[videt::stereo::stage_name(static_cast<videt::stereo::Stage>(s))].push_back(result.stage_ms[s]);
    };
    // Rounds interleave the methods, so that each sees the same machine conditions. In a round
    // each method runs a short burst of frames back to back, as a stream at full rate does, and
    // only the frames after the first are timed: the first one starts from threads the other
    // method left idle (both pools sleep after a while), and waking them costs this VM up to a
    // millisecond.
    constexpr int kBurst = 3;
    std::vector<std::vector<double>> ms(methods.size());
    for (auto& m : methods) m.run();  // warm-up: first-frame allocations, caches
    for (int round = 0; round < o.repeat; ++round)
        for (std::size_t i = 0; i < methods.size(); ++i) {
            if (round % methods[i].every) continue;
            methods[i].run();
            for (int f = 1; f < kBurst; ++f) {
                const auto t0 = Clock::now();
                methods[i].run();
                ms[i].push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
                if (i == vsa_index) record_stages();
            }
        }
    std::vector<Measurement> rows;
    for (std::size_t i = 0; i < methods.size(); ++i)
        rows.push_back({methods[i].name, c, threads, median(ms[i]), *std::min_element(ms[i].begin(), ms[i].end()), {}});
    for (auto& [name, v] : stages) rows.back().stage_ms[name] = median(v);
    return rows;
}

// The rows of one configuration and thread count, StereoBM 9x9 first, the VSA last.
void print_rows(const std::vector<Measurement>& rows) {
    const double bm9_ms = rows.front().ms_median;
    for (const auto& m : rows) {
        const Config& c = m.config;
        const double pd = double(c.width) * c.height * c.disparities;
        std::printf("%-16s %4dx%-4d/%-3d %3d %10.2f %9.2f %8.1f %12.0f %8.2fx\n", m.method.c_str(), c.width, c.height,
                    c.disparities, m.threads, m.ms_median, m.ms_min, 1000.0 / m.ms_median, pd / m.ms_median / 1e3,
                    bm9_ms / m.ms_median);
    }
    std::printf("  VSA stages (ms, median):");
    for (const auto& [name, ms] : rows.back().stage_ms) std::printf(" %s %.2f", name.c_str(), ms);
    std::printf("\n");
}

void write_json(const std::string& path, const std::vector<Measurement>& all, videt::SimdLevel simd) {
    nlohmann::json j;
    const CpuId id = cpu_id();
    j["cpu"] = cpu_name();
    j["cpu_vendor"] = id.vendor;
    j["cpu_family"] = id.family;
    j["cpu_model"] = id.model;
    j["cpu_stepping"] = id.stepping;
    j["simd"] = videt::simd_name(videt::resolve_simd(simd));
    j["gathers_slow"] = videt::gathers_slow();  // videt/simd.hpp: the AVX2 kernels then use scalar loads
    j["opencv"] = CV_VERSION;
    for (const auto& m : all) {
        nlohmann::json r{{"method", m.method},  {"width", m.config.width}, {"height", m.config.height},
                         {"disparities", m.config.disparities}, {"threads", m.threads}, {"ms_median", m.ms_median},
                         {"ms_min", m.ms_min}};
        if (!m.stage_ms.empty()) r["stage_ms"] = m.stage_ms;
        j["runs"].push_back(r);
    }
    std::ofstream(path) << j.dump(2) << "\n";
}

// The comparison: every configuration at one thread and at --threads-all, then the JSON and plot.
int compare_methods(const BenchOptions& o) {
    std::vector<Config> configs{{320, 240, 32}, {640, 480, 64}, {1280, 720, 128}};
    if (o.quick) configs = {{640, 480, 64}};
    std::vector<int> thread_counts{1};
    if (o.threads_all > 1) thread_counts.push_back(o.threads_all);
    std::printf("CPU: %s; VSA kernels: %s (gathers %s); OpenCV %s\n", cpu_line().c_str(),
                videt::simd_name(videt::resolve_simd(o.simd)), videt::gathers_slow() ? "slow: scalar loads" : "used",
                CV_VERSION);
    std::printf("%-16s %-14s %3s %10s %9s %8s %12s %9s\n", "method", "size/disp", "thr", "ms/frame", "ms (min)", "fps",
                "Mpd/s", "vs BM9x9");
    std::vector<Measurement> all;
    for (const Config& c : configs)
        for (int threads : thread_counts) {
            const std::vector<Measurement> rows = time_methods(c, threads, o);
            print_rows(rows);
            all.insert(all.end(), rows.begin(), rows.end());
        }
    if (!o.json_path.empty()) write_json(o.json_path, all, o.simd);
    if (!o.plot_path.empty()) write_plot(o.plot_path, all, configs, thread_counts);
    return 0;
}

void add_options(CLI::App& app, BenchOptions& o) {
    app.add_option("--repeat", o.repeat, "Rounds of interleaved bursts per configuration")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    app.add_option("--threads-all", o.threads_all, "The second thread count (the first is 1); default: every core")
        ->check(CLI::Range(1, 4096))
        ->capture_default_str();
    app.add_option("--json", o.json_path, "Write the measurements and the CPU as JSON here");
    app.add_option("--plot", o.plot_path, "Write an SVG plot of time per frame against resolution here");
    app.add_flag("--quick", o.quick, "640x480/64 only");
    app.add_flag("--levels", o.levels, "Instead: the VSA at 640x480/64 on one thread at each SIMD level the CPU has");
    videt::cli::add_simd_option(app, o.simd,
                                "The VSA's kernels: scalar, sse2, avx2, avx512 or best (the widest the CPU has)");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"bench_stereo: videt's VSA against OpenCV StereoBM and StereoSGBM on synthetic pairs"};
    BenchOptions o;
    add_options(app, o);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "bench_stereo: error: %s (see --help)\n", e.what());
        return 2;
    }
    if (!videt::simd_supported(o.simd)) {
        std::fprintf(stderr, "bench_stereo: error: --simd %s: this CPU does not have it\n", videt::simd_name(o.simd));
        return 2;
    }
    return o.levels ? time_simd_levels(o.repeat) : compare_methods(o);
}
