// Software renderer for relief previews: vertices projected by a perspective camera framed on
// the model, triangles filled with a z-buffer (1/depth, perspective-correct attributes), Lambert
// shading of interpolated vertex normals with an ambient term, texture sampled bilinearly.
// Rendering at `supersample` times the size and averaging down smooths the edges.
#include "videt/relief/render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesh_arrays.hpp"
#include "videt/error.hpp"
#include "view.hpp"

namespace videt::relief {
namespace {

struct Albedo {
    float r, g, b;
};

Albedo sample_texture(const ImageU8& texture, float u, float v_up) {
    const float x = std::clamp(u * texture.width() - 0.5f, 0.0f, texture.width() - 1.0f);
    const float y = std::clamp((1.0f - v_up) * texture.height() - 0.5f, 0.0f, texture.height() - 1.0f);
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
    const int x1 = std::min(x0 + 1, texture.width() - 1), y1 = std::min(y0 + 1, texture.height() - 1);
    const float fx = x - x0, fy = y - y0;
    float rgb[3];
    const int channels = texture.channels();
    for (int c = 0; c < 3; ++c) {
        const int k = channels == 3 ? c : 0;
        const float top = texture(x0, y0, k) * (1 - fx) + texture(x1, y0, k) * fx;
        const float bottom = texture(x0, y1, k) * (1 - fx) + texture(x1, y1, k) * fx;
        rgb[c] = (top * (1 - fy) + bottom * fy) * (1.0f / 255.0f);
    }
    return {rgb[0], rgb[1], rgb[2]};
}

// The vertices on the (supersampled) screen: pixel coordinates and 1/depth, mm^-1.
struct Screen {
    std::vector<float> x, y, inv_depth;
};

// Projects the mesh through the camera and frames it in width x height px with a 4 % margin.
Screen project(const MeshArrays& mesh, const ViewCamera& camera, int width, int height) {
    const std::size_t n = mesh.vertex_count();
    Screen s{std::vector<float>(n), std::vector<float>(n), std::vector<float>(n)};
    // Normalised image-plane coordinates and 1/depth.
    const Eigen::Matrix3d to_camera = camera.rotation.transpose();
    double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
    for (std::size_t v = 0; v < n; ++v) {
        const Vec3 p(mesh.position[3 * v], mesh.position[3 * v + 1], mesh.position[3 * v + 2]);
        const Vec3 c = to_camera * (p - camera.eye_mm);
        const double depth = std::max(-c.z(), 1e-6);
        const double x = c.x() / depth, y = c.y() / depth;
        s.x[v] = static_cast<float>(x), s.y[v] = static_cast<float>(y);
        s.inv_depth[v] = static_cast<float>(1.0 / depth);
        lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x), lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
    }
    const double scale = 0.92 * std::min(width / std::max(hi_x - lo_x, 1e-9), height / std::max(hi_y - lo_y, 1e-9));
    const double mid_x = 0.5 * (lo_x + hi_x), mid_y = 0.5 * (lo_y + hi_y);
    for (std::size_t v = 0; v < n; ++v) {
        s.x[v] = static_cast<float>(0.5 * width + scale * (s.x[v] - mid_x));
        s.y[v] = static_cast<float>(0.5 * height - scale * (s.y[v] - mid_y));
    }
    return s;
}

// The supersampled picture being drawn: 1/depth per pixel (0 = far) and RGB colour, 0..1.
struct Frame {
    Frame(int w, int h, float background)
        : width(w), height(h), depth(static_cast<std::size_t>(w) * h, 0.0f),
          colour(3 * static_cast<std::size_t>(w) * h, background) {}
    int width, height;
    std::vector<float> depth, colour;
};

// Fills triangle t into the frame where it is nearer than what is there: perspective-correct
// normal and texture coordinates, Lambert shading by `light` (unit, model frame) with an
// ambient term.
void draw_triangle(const MeshArrays& mesh, std::size_t t, const Screen& screen, const ViewCamera& camera,
                   const Vec3& light, const ImageU8& texture, Frame& frame) {
    const std::vector<float>& sx = screen.x;
    const std::vector<float>& sy = screen.y;
    const std::vector<float>& inv_depth = screen.inv_depth;
    const int width = frame.width, height = frame.height;
    const auto lx = static_cast<float>(light.x()), ly = static_cast<float>(light.y());
    const auto lz = static_cast<float>(light.z());
    const std::uint32_t a = mesh.index[3 * t], b = mesh.index[3 * t + 1], c = mesh.index[3 * t + 2];
    const float ax = sx[a], ay = sy[a], bx = sx[b], by = sy[b], cx = sx[c], cy = sy[c];
    const float area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    if (std::abs(area) < 1e-12f) return;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({ax, bx, cx}))));
    const int x1 = std::min(width - 1, static_cast<int>(std::ceil(std::max({ax, bx, cx}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({ay, by, cy}))));
    const int y1 = std::min(height - 1, static_cast<int>(std::ceil(std::max({ay, by, cy}))));
    if (x0 > x1 || y0 > y1) return;
    // Faces seen from behind are lit on their back side.
    const Vec3 pa(mesh.position[3 * a], mesh.position[3 * a + 1], mesh.position[3 * a + 2]);
    const Vec3 face = (Vec3(mesh.position[3 * b], mesh.position[3 * b + 1], mesh.position[3 * b + 2]) - pa)
                          .cross(Vec3(mesh.position[3 * c], mesh.position[3 * c + 1], mesh.position[3 * c + 2]) - pa);
    const float side = face.dot(camera.eye_mm - pa) >= 0 ? 1.0f : -1.0f;
    const float inv_area = 1.0f / area;
    for (int y = y0; y <= y1; ++y) {
        const float py = y + 0.5f;
        for (int x = x0; x <= x1; ++x) {
            const float px = x + 0.5f;
            const float wa = ((bx - px) * (cy - py) - (by - py) * (cx - px)) * inv_area;
            const float wb = ((cx - px) * (ay - py) - (cy - py) * (ax - px)) * inv_area;
            const float wc = 1.0f - wa - wb;
            if (wa < 0 || wb < 0 || wc < 0) continue;
            const float z = wa * inv_depth[a] + wb * inv_depth[b] + wc * inv_depth[c];
            const std::size_t k = static_cast<std::size_t>(y) * width + x;
            if (z <= frame.depth[k]) continue;
            frame.depth[k] = z;
            // Perspective-correct weights.
            const float pa_w = wa * inv_depth[a] / z, pb_w = wb * inv_depth[b] / z, pc_w = wc * inv_depth[c] / z;
            float nx = pa_w * mesh.normal[3 * a] + pb_w * mesh.normal[3 * b] + pc_w * mesh.normal[3 * c];
            float ny = pa_w * mesh.normal[3 * a + 1] + pb_w * mesh.normal[3 * b + 1] + pc_w * mesh.normal[3 * c + 1];
            float nz = pa_w * mesh.normal[3 * a + 2] + pb_w * mesh.normal[3 * b + 2] + pc_w * mesh.normal[3 * c + 2];
            const float len = std::sqrt(nx * nx + ny * ny + nz * nz);
            const float lambert = len > 0 ? std::max(0.0f, side * (nx * lx + ny * ly + nz * lz) / len) : 0.0f;
            const float shade = 0.3f + 0.7f * lambert;
            Albedo albedo{0.85f, 0.85f, 0.85f};
            if (!texture.empty()) {
                const float u = pa_w * mesh.uv[2 * a] + pb_w * mesh.uv[2 * b] + pc_w * mesh.uv[2 * c];
                const float v = pa_w * mesh.uv[2 * a + 1] + pb_w * mesh.uv[2 * b + 1] + pc_w * mesh.uv[2 * c + 1];
                albedo = sample_texture(texture, u, v);
            }
            frame.colour[3 * k] = albedo.r * shade;
            frame.colour[3 * k + 1] = albedo.g * shade;
            frame.colour[3 * k + 2] = albedo.b * shade;
        }
    }
}

// The RGB picture: the mean of each ss x ss block of the frame, as 8-bit levels.
ImageU8 average_down(const Frame& frame, int ss) {
    const int width_px = frame.width / ss, height_px = frame.height / ss;
    ImageU8 image(width_px, height_px, 3);
    const float norm = 255.0f / (ss * ss);
    for (int y = 0; y < height_px; ++y) {
        for (int x = 0; x < width_px; ++x) {
            for (int ch = 0; ch < 3; ++ch) {
                float sum = 0.0f;
                for (int dy = 0; dy < ss; ++dy)
                    for (int dx = 0; dx < ss; ++dx)
                        sum += frame.colour[3 * ((static_cast<std::size_t>(y) * ss + dy) * frame.width + x * ss + dx) +
                                            ch];
                image(x, y, ch) = static_cast<std::uint8_t>(std::clamp(std::lround(sum * norm), 0L, 255L));
            }
        }
    }
    return image;
}

}  // namespace

void RenderOptions::validate() const {
    if (width_px < 16 || height_px < 16 || width_px > 8192 || height_px > 8192)
        throw ParameterError("RenderOptions::size", "width and height must be 16..8192 px (got " +
                                                        std::to_string(width_px) + "x" + std::to_string(height_px) + ")");
    if (supersample < 1 || supersample > 4) throw ParameterError("RenderOptions::supersample", "must be 1..4");
    if (!(fov_deg > 1.0 && fov_deg < 150.0)) throw ParameterError("RenderOptions::fov_deg", "must be 1..150 degrees");
    if (!std::isfinite(yaw_deg) || !(pitch_deg > -89.0 && pitch_deg < 89.0))
        throw ParameterError("RenderOptions::view", "yaw must be finite and pitch within -89..89 degrees");
}

ImageU8 render_relief(const ReliefModel& model, const ImageU8& texture, const RenderOptions& options) {
    options.validate();
    check_export_input("render", model, texture);
    const MeshArrays mesh = mesh_arrays(model);
    const ViewCamera camera = rotated_view(mesh.bounds(), options.yaw_deg, options.pitch_deg, options.fov_deg);
    const int ss = options.supersample;
    Frame frame(options.width_px * ss, options.height_px * ss, options.background / 255.0f);
    const Screen screen = project(mesh, camera, frame.width, frame.height);
    const Vec3 light = (camera.rotation * Vec3(-0.45, 0.6, 0.65)).normalized();
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
        draw_triangle(mesh, t, screen, camera, light, texture, frame);
    return average_down(frame, ss);
}

ImageU8 disparity_preview(const ImageF32& disparity_px) {
    if (disparity_px.channels() != 1) throw Error("disparity preview: the map must have 1 channel");
    constexpr float kInf = std::numeric_limits<float>::infinity();
    float lo = kInf, hi = -kInf;
    for (std::size_t k = 0; k < disparity_px.size(); ++k) {
        const float d = disparity_px.data()[k];
        if (d >= 0.0f && d < kInf) lo = std::min(lo, d), hi = std::max(hi, d);
    }
    ImageU8 preview(disparity_px.width(), disparity_px.height(), 1, 0);
    const float scale = hi > lo ? 254.0f / (hi - lo) : 0.0f;
    for (std::size_t k = 0; k < disparity_px.size(); ++k) {
        const float d = disparity_px.data()[k];
        if (d >= 0.0f && d < kInf)
            preview.data()[k] = static_cast<std::uint8_t>(hi > lo ? 1 + std::lround((d - lo) * scale) : 255);
    }
    return preview;
}

}  // namespace videt::relief
