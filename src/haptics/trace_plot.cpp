// SVG rendering of an exploration trace over the relief.
#include "videt/haptics/trace_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace videt::haptics {
namespace {

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    return buf;
}

std::string escape(const std::string& text) {
    std::string out;
    for (char c : text) {
        if (c == '<') out += "&lt;";
        else if (c == '>') out += "&gt;";
        else if (c == '&') out += "&amp;";
        else if (c == '"') out += "&quot;";
        else out += c;
    }
    return out;
}

}  // namespace

std::string trace_plot_svg(const std::vector<TraceSample>& samples, const Surface& surface, double extent_x_mm,
                           double extent_y_mm, const TracePlotOptions& options) {
    const double width = std::max(320, options.width_px);
    const double margin = 50.0;
    extent_x_mm = std::max(extent_x_mm, 1.0);
    extent_y_mm = std::max(extent_y_mm, 1.0);
    // Oblique view from above the front edge: screen x = x + 0.3·y, screen y = −(0.65·y + z)
    // (y recedes upward, heights at true scale).
    const double depth_x = 0.3, depth_y = 0.65, z_gain = 1.0;
    double z_top = 0.0;
    for (const TraceSample& s : samples)
        if (std::isfinite(s.surface_z_mm)) z_top = std::max(z_top, static_cast<double>(s.surface_z_mm));
    const int grid = 64;
    for (int j = 0; j <= grid; ++j)
        for (int i = 0; i <= grid; ++i)
            if (!surface.empty())
                z_top = std::max(z_top, surface.height_mm(extent_x_mm * i / grid, extent_y_mm * j / grid));
    const double view_w_mm = extent_x_mm + depth_x * extent_y_mm;
    const double scale = (width - 2 * margin) / view_w_mm;
    const double top_y0 = margin + 10.0 + scale * (depth_y * extent_y_mm + z_gain * (z_top + 10.0));
    auto sx = [&](double x, double y) { return margin + scale * (x + depth_x * y); };
    auto sy = [&](double y, double z) { return top_y0 - scale * (depth_y * y + z_gain * z); };

    const double profile_h = 220.0;
    const double profile_top = top_y0 + 50.0;
    const double height = profile_top + profile_h + 60.0;
    std::string svg;
    svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width) + "\" height=\"" + num(height) +
           "\" viewBox=\"0 0 " + num(width) + " " + num(height) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
    svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    svg += "<text x=\"" + num(margin) + "\" y=\"24\" font-size=\"15\">" + escape(options.title) + "</text>\n";

    // Relief profiles, back (large y) to front, each filled white down to the base so that it
    // hides what lies behind it.
    const int profiles = std::max(2, options.profiles);
    const int steps = 200;
    svg += "<g stroke=\"#777\" stroke-width=\"0.7\" fill=\"white\">\n";
    for (int p = profiles - 1; p >= 0; --p) {
        const double y = extent_y_mm * p / (profiles - 1);
        std::string pts;
        for (int k = 0; k <= steps; ++k) {
            const double x = extent_x_mm * k / steps;
            const double z = surface.empty() ? 0.0 : surface.height_mm(x, y);
            pts += num(sx(x, y)) + "," + num(sy(y, std::isfinite(z) ? z : 0.0)) + " ";
        }
        pts += num(sx(extent_x_mm, y)) + "," + num(sy(y, 0.0)) + " " + num(sx(0.0, y)) + "," + num(sy(y, 0.0));
        svg += "<polygon points=\"" + pts + "\"/>\n";
    }
    svg += "</g>\n";

    // The trace, thinned, in runs of equal contact state.
    const std::size_t n = samples.size();
    const std::size_t stride = std::max<std::size_t>(1, n / std::max(1, options.max_points));
    auto draw_runs = [&](auto to_point, const char* extra) {
        std::size_t k = 0;
        while (k < n) {
            const bool contact = samples[k].contact;
            std::string pts;
            std::size_t m = k;
            for (; m < n && samples[m].contact == contact; m += stride) pts += to_point(samples[m]) + " ";
            if (m < n) pts += to_point(samples[m]) + " ";
            svg += std::string("<polyline fill=\"none\" stroke=\"") + (contact ? "#d62728" : "#1f77b4") +
                   "\" stroke-width=\"1.2\" " + extra + "points=\"" + pts + "\"/>\n";
            while (m < n && samples[m].contact == contact) ++m;
            k = std::max(m, k + 1);
        }
    };
    draw_runs([&](const TraceSample& s) { return num(sx(s.x_mm, s.y_mm)) + "," + num(sy(s.y_mm, s.z_mm)); }, "");
    svg += "<text x=\"" + num(margin) + "\" y=\"" + num(top_y0 + 22) +
           "\">3D view: relief profiles (gray); thimble trace in contact (red) and in free space (blue)</text>\n";

    // Profile panel: z and surface z along time.
    if (n > 0) {
        const double t0 = samples.front().t_s, t1 = std::max(static_cast<double>(samples.back().t_s), t0 + 1e-3);
        double zlo = 0.0, zhi = 1.0;
        for (const TraceSample& s : samples) {
            if (std::isfinite(s.z_mm)) zlo = std::min(zlo, static_cast<double>(s.z_mm)), zhi = std::max(zhi, static_cast<double>(s.z_mm));
            if (std::isfinite(s.surface_z_mm)) zhi = std::max(zhi, static_cast<double>(s.surface_z_mm));
        }
        zhi += 2.0;
        const double left = margin, right = width - margin;
        auto px = [&](double t) { return left + (right - left) * (t - t0) / (t1 - t0); };
        auto py = [&](double z) { return profile_top + profile_h * (1.0 - (z - zlo) / (zhi - zlo)); };
        svg += "<rect x=\"" + num(left) + "\" y=\"" + num(profile_top) + "\" width=\"" + num(right - left) + "\" height=\"" +
               num(profile_h) + "\" fill=\"none\" stroke=\"#333\"/>\n";
        // Contact shading.
        std::size_t k = 0;
        while (k < n) {
            if (!samples[k].contact) {
                ++k;
                continue;
            }
            std::size_t m = k;
            while (m < n && samples[m].contact) ++m;
            const double a = px(samples[k].t_s), b = px(samples[std::min(m, n - 1)].t_s);
            if (b - a >= 0.5)
                svg += "<rect x=\"" + num(a) + "\" y=\"" + num(profile_top) + "\" width=\"" + num(b - a) + "\" height=\"" +
                       num(profile_h) + "\" fill=\"#fde0dc\"/>\n";
            k = m;
        }
        std::string surf, thimble;
        for (std::size_t m = 0; m < n; m += stride) {
            const TraceSample& s = samples[m];
            if (std::isfinite(s.surface_z_mm)) surf += num(px(s.t_s)) + "," + num(py(s.surface_z_mm)) + " ";
            if (std::isfinite(s.z_mm)) thimble += num(px(s.t_s)) + "," + num(py(s.z_mm)) + " ";
        }
        svg += "<polyline fill=\"none\" stroke=\"#555\" stroke-width=\"1.5\" points=\"" + surf + "\"/>\n";
        svg += "<polyline fill=\"none\" stroke=\"#d62728\" stroke-width=\"0.9\" points=\"" + thimble + "\"/>\n";
        // Axes labels and ticks.
        for (int tick = 0; tick <= 5; ++tick) {
            const double z = zlo + (zhi - zlo) * tick / 5.0;
            svg += "<text x=\"" + num(left - 6) + "\" y=\"" + num(py(z) + 4) + "\" text-anchor=\"end\">" + num(z) + "</text>\n";
            const double t = t0 + (t1 - t0) * tick / 5.0;
            svg += "<text x=\"" + num(px(t)) + "\" y=\"" + num(profile_top + profile_h + 16) + "\" text-anchor=\"middle\">" +
                   num(t) + "</text>\n";
        }
        svg += "<text x=\"" + num(left) + "\" y=\"" + num(profile_top - 8) +
               "\">Along the path: thimble z (red) and relief height under it (gray), mm; contact shaded</text>\n";
        svg += "<text x=\"" + num((left + right) / 2) + "\" y=\"" + num(profile_top + profile_h + 34) +
               "\" text-anchor=\"middle\">time, s</text>\n";
    }
    svg += "</svg>\n";
    return svg;
}

}  // namespace videt::haptics
