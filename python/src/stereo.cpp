// videt.StereoMatcher: the Videt Stereo Algorithm for one image size, with the `videt stereo`
// command's parameters as keywords (the flags with underscores), its own thread pool, and the GIL
// released while it matches. Calls on one matcher from several Python threads take turns (a
// mutex, waited for without the GIL); separate matchers run at the same time.
#include <pybind11/stl.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "videt/error.hpp"
#include "videt/stereo/matcher.hpp"
#include "videt/stereo/params.hpp"

namespace videt::python {
namespace {

using stereo::StereoParams;

constexpr const char* kMatcherDoc = R"(StereoMatcher(width, height, *, max_disparity=63, ...)

The Videt Stereo Algorithm (VSA) for rectified pairs of one size: build it once, then
match(left, right) each pair. Left and right are 8-bit gray views (uint8, (height, width),
C-contiguous; videt.read_image(path, gray=True) or videt.to_gray(rgb)); disparities are in px,
left-referenced (left (x, y) matches right (x - d, y)). The maps equal `videt stereo`'s with the
same parameters, byte for byte.

Parameters (the `videt stereo` flags, dashes as underscores; defaults as the command's):
  width, height      size of each view, px
  max_disparity      largest disparity searched, px (inclusive; below width, at most 4000)
  min_disparity      smallest disparity searched, px
  window             SAD window side, px (odd, 3..15)
  cost_truncation    largest |L - R| a pixel adds to a window's cost, gray levels (1..255; 255: plain SAD)
  norm_window        side of the window whose mean is subtracted, px (odd, 3..31)
  lr_tolerance       left-right check tolerance, px
  texture_variance   texture check: minimum window variance, gray levels^2
  median             median filter side, px (0 or 1: off; odd up to 15)
  smooth             separable median of the dense map after the fill, taps (0 or 1: off; odd up to 15)
  fill_gradient      largest disparity gradient interpolated across a hole, px/px
  lr_check           left-right consistency check (False: --no-lr-check)
  texture_check      texture check (False: --no-texture-check)
  uniqueness         uniqueness check (False: --no-uniqueness)
  subpixel           1/4 px refinement (False: --no-subpixel)
  fill               fill unmatched pixels in the final map (False: --no-fill)
  simd               kernels: "scalar", "sse2", "avx2", "avx512" or "best" (all give identical maps)
  threads            worker threads of the matcher's own pool (0 = all cores, as --threads)

A bad value raises videt.ParameterError with the command's message ("--window: 8 must be odd,
from 3 to 15"). The GIL is released while a pair is matched: other Python threads run meanwhile.
One matcher serves one pair at a time (calls from several threads take turns); use one matcher
per thread to match in parallel.)";

class PyStereoMatcher {
public:
    PyStereoMatcher(int width, int height, const StereoParams& params, int threads) {
        if (threads < 0) throw ParameterError("--threads", "must be >= 0 (0 = all cores)");
        params.validate(width, height);
        pool_ = std::make_unique<ThreadPool>(threads);
        matcher_ = std::make_unique<stereo::StereoMatcher>(params, width, height, *pool_);
    }

    py::array_t<float> match(const py::array& left, const py::array& right) {
        ImageF32 disparity;
        {
            const Inputs in = inputs(left, right);
            py::gil_scoped_release release;
            const std::lock_guard lock(mutex_);
            compute(in);
            disparity = std::move(result_.disparity);
        }
        return to_array(std::move(disparity));
    }

    py::dict match_all(const py::array& left, const py::array& right) {
        stereo::StereoResult out;
        double seconds = 0.0;
        {
            const Inputs in = inputs(left, right);
            py::gil_scoped_release release;
            const std::lock_guard lock(mutex_);
            compute(in);
            seconds = last_compute_s_;
            out = std::move(result_);
        }
        py::dict d;
        d["disparity"] = to_array(std::move(out.disparity));
        d["semi_dense"] = to_array(std::move(out.semi_dense));
        d["rejection"] = to_array(std::move(out.rejection));
        py::dict stages;
        for (int s = 0; s < static_cast<int>(stereo::Stage::count); ++s)
            stages[stereo::stage_name(static_cast<stereo::Stage>(s))] = out.stage_ms[s];
        d["stage_ms"] = stages;
        d["compute_s"] = seconds;
        d["matched_pixels"] = out.matched_pixels;
        d["at_last_disparity_pixels"] = out.at_last_disparity_pixels;
        d["at_last_disparity_share"] = out.at_last_disparity_share();
        return d;
    }

    // The benchmark's reference (bench/bench_python.py): the pair matched `repeats` times in a C++
    // loop, the views copied once and the result's storage reused, as a C++ program calls it.
    std::vector<double> time_compute(const py::array& left, const py::array& right, int repeats) {
        std::vector<double> seconds;
        const Inputs in = inputs(left, right);
        py::gil_scoped_release release;
        const std::lock_guard lock(mutex_);
        copy_into(in.left, left_);
        copy_into(in.right, right_);
        for (int i = 0; i < repeats; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            matcher_->compute(left_, right_, result_);
            seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        return seconds;
    }

    int width() const { return matcher_->width(); }
    int height() const { return matcher_->height(); }
    int threads() const { return pool_->size(); }
    const StereoParams& params() const { return matcher_->params(); }
    double last_compute_s() {
        py::gil_scoped_release release;
        const std::lock_guard lock(mutex_);
        return last_compute_s_;
    }

private:
    struct Inputs {
        py::array_t<std::uint8_t> left, right;
    };

    Inputs inputs(const py::array& left, const py::array& right) const {
        Inputs in{input_array<std::uint8_t>(left, "left", false), input_array<std::uint8_t>(right, "right", false)};
        for (const auto& [array, name] : {std::pair{&in.left, "left"}, std::pair{&in.right, "right"}})
            if (array->shape(0) != height() || array->shape(1) != width())
                throw py::value_error(std::string(name) + ": shape (" + std::to_string(array->shape(0)) + ", " +
                                      std::to_string(array->shape(1)) + ") differs from the matcher's (" +
                                      std::to_string(height()) + ", " + std::to_string(width()) + ")");
        return in;
    }

    // Under mutex_, without the GIL: the arrays' pixels into the matcher's views, then VSA.
    void compute(const Inputs& in) {
        copy_into(in.left, left_);
        copy_into(in.right, right_);
        const auto t0 = std::chrono::steady_clock::now();
        matcher_->compute(left_, right_, result_);
        last_compute_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

    std::unique_ptr<ThreadPool> pool_;
    std::unique_ptr<stereo::StereoMatcher> matcher_;
    std::mutex mutex_;  // one compute at a time: the views, the result and the pool are the matcher's
    ImageU8 left_, right_;
    stereo::StereoResult result_;
    double last_compute_s_ = 0.0;
};

py::dict params_dict(const StereoParams& p) {
    using namespace pybind11::literals;
    return py::dict("max_disparity"_a = p.max_disparity, "min_disparity"_a = p.min_disparity, "window"_a = p.window,
                    "cost_truncation"_a = p.cost_truncation, "norm_window"_a = p.norm_window,
                    "lr_tolerance"_a = p.left_right_tolerance_px, "texture_variance"_a = p.texture_min_variance,
                    "median"_a = p.median_window, "smooth"_a = p.smooth_window, "fill_gradient"_a = p.fill_max_gradient,
                    "lr_check"_a = p.left_right_check, "texture_check"_a = p.texture_check,
                    "uniqueness"_a = p.uniqueness_check, "subpixel"_a = p.subpixel, "fill"_a = p.fill,
                    "simd"_a = simd_name(p.simd));
}

}  // namespace

void bind_stereo(py::module_& m) {
    const StereoParams d;
    py::class_<PyStereoMatcher>(m, "StereoMatcher", kMatcherDoc)
        .def(py::init([](int width, int height, int max_disparity, int min_disparity, int window, int cost_truncation,
                         int norm_window, int lr_tolerance, double texture_variance, int median, int smooth,
                         double fill_gradient, bool lr_check, bool texture_check, bool uniqueness, bool subpixel,
                         bool fill, const std::string& simd, int threads) {
                 StereoParams p{.min_disparity = min_disparity, .max_disparity = max_disparity, .window = window,
                                .norm_window = norm_window, .cost_truncation = cost_truncation, .left_right_check = lr_check,
                                .left_right_tolerance_px = lr_tolerance, .texture_check = texture_check,
                                .texture_min_variance = texture_variance, .uniqueness_check = uniqueness,
                                .subpixel = subpixel, .median_window = median, .fill = fill,
                                .fill_max_gradient = fill_gradient, .smooth_window = smooth};
                 if (!parse_simd(simd.c_str(), p.simd))
                     throw ParameterError("StereoParams::simd", "'" + simd + "' is not one of scalar, sse2, avx2, avx512, best");
                 return std::make_unique<PyStereoMatcher>(width, height, p, threads);
             }),
             py::arg("width"), py::arg("height"), py::kw_only(), py::arg("max_disparity") = d.max_disparity,
             py::arg("min_disparity") = d.min_disparity, py::arg("window") = d.window,
             py::arg("cost_truncation") = d.cost_truncation, py::arg("norm_window") = d.norm_window,
             py::arg("lr_tolerance") = d.left_right_tolerance_px, py::arg("texture_variance") = d.texture_min_variance,
             py::arg("median") = d.median_window, py::arg("smooth") = d.smooth_window,
             py::arg("fill_gradient") = d.fill_max_gradient, py::arg("lr_check") = d.left_right_check,
             py::arg("texture_check") = d.texture_check, py::arg("uniqueness") = d.uniqueness_check,
             py::arg("subpixel") = d.subpixel, py::arg("fill") = d.fill, py::arg("simd") = "best",
             py::arg("threads") = 0)
        .def("match", &PyStereoMatcher::match, py::arg("left"), py::arg("right"),
             R"(Matches a rectified pair: left and right uint8 (height, width), C-contiguous.

Returns the final dense disparity, float32 (height, width), px; +inf where unknown. The array owns
its pixels and outlives the matcher. The GIL is released while VSA runs.)")
        .def("match_all", &PyStereoMatcher::match_all, py::arg("left"), py::arg("right"),
             R"(Matches a pair like match() and returns everything VSA made, as a dict:
  disparity   final dense map, float32, px (+inf: unknown)
  semi_dense  after validation and sub-pixel, float32, px (+inf: rejected)
  rejection   uint8, the reason each rejected pixel of semi_dense was rejected (0: accepted)
  stage_ms    {stage: ms} of this call (preprocess, match, validate, subpixel, median, fill, smooth)
  compute_s   the C++ matcher's time for the pair, s
  matched_pixels, at_last_disparity_pixels, at_last_disparity_share  (the range check of `videt stereo`))")
        .def("_time_compute", &PyStereoMatcher::time_compute, py::arg("left"), py::arg("right"), py::arg("repeats"),
             "For bench/bench_python.py: seconds of each of `repeats` matches of the pair in a C++ loop (no Python between)")
        .def_property_readonly("width", &PyStereoMatcher::width, "View width, px")
        .def_property_readonly("height", &PyStereoMatcher::height, "View height, px")
        .def_property_readonly("threads", &PyStereoMatcher::threads, "Threads of the matcher's pool (the caller's included)")
        .def_property_readonly(
            "params", [](const PyStereoMatcher& self) { return params_dict(self.params()); },
            "The parameters as a dict of the constructor's keywords")
        .def_property_readonly("last_compute_s", &PyStereoMatcher::last_compute_s,
                               "Seconds the C++ matcher took for the last pair (without the Python call around it)")
        .def("__repr__", [](const PyStereoMatcher& self) {
            return "videt.StereoMatcher(" + std::to_string(self.width()) + ", " + std::to_string(self.height()) +
                   ", max_disparity=" + std::to_string(self.params().max_disparity) +
                   ", window=" + std::to_string(self.params().window) + ", threads=" + std::to_string(self.threads()) + ")";
        });
}

}  // namespace videt::python
