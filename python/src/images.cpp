// Images in Python: reading and writing PNG, JPEG (read), PGM/PPM and PFM as NumPy arrays
// (include/videt/image_io.hpp), and the gray conversion the matcher's inputs go through.
#include <algorithm>
#include <cctype>
#include <string>

#include "bindings.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"

namespace videt::python {
namespace {

std::string lower_extension(const std::string& path) {
    const std::size_t dot = path.find_last_of('.');
    const std::size_t slash = path.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

py::array read_image_array(const std::string& path, bool gray) {
    if (gray) {
        ImageU8 image;
        {
            py::gil_scoped_release release;
            image = read_gray8(path);
        }
        return to_array(std::move(image));
    }
    // 8-bit files as uint8 without a widening copy; 16-bit ones as uint16.
    if (read_image_info(path).bit_depth == 8) {
        ImageU8 image;
        {
            py::gil_scoped_release release;
            image = read_image8(path);
        }
        return to_array(std::move(image));
    }
    DecodedImage decoded;
    {
        py::gil_scoped_release release;
        decoded = read_image(path);
    }
    return to_array(std::move(decoded.samples));
}

void write_image_array(const std::string& path, const py::array& image) {
    const std::string ext = lower_extension(path);
    const bool png = ext == "png", pnm = ext == "pgm" || ext == "ppm" || ext == "pnm";
    if (ext == "pfm") {
        const ImageF32 f = to_image<float>(image, "image", true);
        py::gil_scoped_release release;
        write_pfm(path, f);
        return;
    }
    if (!png && !pnm) throw Error(path + ": unknown image extension (give .png, .pgm, .ppm, .pnm or .pfm)");
    const auto array = py::reinterpret_borrow<py::object>(image);
    if (py::isinstance<py::array_t<std::uint16_t>>(array)) {
        const ImageU16 u16 = to_image<std::uint16_t>(image, "image", true);
        py::gil_scoped_release release;
        png ? write_png(path, u16) : write_pnm(path, u16);
        return;
    }
    const ImageU8 u8 = to_image<std::uint8_t>(image, "image", true);
    py::gil_scoped_release release;
    png ? write_png(path, u8) : write_pnm(path, u8);
}

}  // namespace

void bind_images(py::module_& m) {
    m.def("read_image", &read_image_array, py::arg("path"), py::arg("gray") = false,
          R"(Reads a PNG, JPEG, PGM or PPM file (chosen by its signature, not its name).

Returns a C-contiguous array that owns the decoded pixels (no copy): uint8 for an 8-bit file,
uint16 for a 16-bit one, shape (height, width) for gray and (height, width, 3) for colour.
gray=True gives 8-bit gray (height, width) uint8 as the videt command reads a stereo view:
colour through the BT.601 luma weights, 16-bit by its high byte.
Raises videt.Error naming the file on a missing, unreadable or malformed file.)");
    m.def("write_image", &write_image_array, py::arg("path"), py::arg("image"),
          R"(Writes an image by the extension of path: .png (uint8 or uint16), .pgm/.ppm/.pnm (binary
PNM, uint8 or uint16) or .pfm (float32). image: C-contiguous, (height, width) or (height, width, 3).
The file is written under a temporary name and renamed: a failure leaves no partial file.)");
    m.def(
        "read_pfm",
        [](const std::string& path) {
            ImageF32 image;
            {
                py::gil_scoped_release release;
                image = read_pfm(path);
            }
            return to_array(std::move(image));
        },
        py::arg("path"),
        R"(Reads a PFM (Middlebury float map) as float32, rows top to bottom, (height, width) or
(height, width, 3); the array owns the pixels read (no copy).)");
    m.def(
        "write_pfm",
        [](const std::string& path, const py::array& image) {
            const ImageF32 f = to_image<float>(image, "image", true);
            py::gil_scoped_release release;
            write_pfm(path, f);
        },
        py::arg("path"), py::arg("image"),
        R"(Writes a float32 array, (height, width) or (height, width, 3), as a little-endian PFM, the
bytes `videt stereo -o` writes for the same map.)");
    m.def(
        "read_disparity",
        [](const std::string& path, double disparity_scale) {
            ImageF32 image;
            {
                py::gil_scoped_release release;
                image = read_disparity(path, disparity_scale);
            }
            return to_array(std::move(image));
        },
        py::arg("path"), py::arg("disparity_scale") = 0.0,
        R"(Reads a disparity map in px as float32 (height, width): a 1-channel PFM as it is (+inf or NaN:
invalid), or a gray 8/16-bit PNG/PNM (Middlebury ground truth) as value / disparity_scale with
0 = invalid (+inf); a PNG/PNM needs disparity_scale > 0. A PFM tagged a depth map is refused.)");
    m.def(
        "to_gray",
        [](const py::array& image) {
            const ImageU8 colour = to_image<std::uint8_t>(image, "image", true);
            return to_array(to_gray(colour));
        },
        py::arg("image"),
        R"(8-bit gray of a uint8 image: (height, width, 3) RGB through the BT.601 luma weights in 8.8 fixed
point ((77 R + 150 G + 29 B + 128) >> 8), as the matcher's views are made; a gray one as it is.)");
}

}  // namespace videt::python
