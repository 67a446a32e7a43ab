#pragma once
// Reading and writing images: PNG (8/16-bit gray and RGB, libpng), JPEG (read only: 8-bit gray
// and colour, libjpeg-turbo's TurboJPEG), PGM/PPM (P2/P3/P5/P6, 8 or 16 bit) and PFM (Middlebury
// float maps: 1 or 3 channels, rows stored bottom-to-top).
// Every reader throws videt::Error with a one-line message naming the file on bad input. Before
// it allocates anything it refuses a declared size beyond kMaxImageSide / kMaxImagePixels
// (image.hpp) and one the file cannot hold: PNM and PFM data shorter than the header declares,
// PNG image data more than 1032 times the file's size (deflate's largest expansion). It reads
// only regular files (a pipe or a device has no size to check the header against).
// Every writer writes to a temporary file beside the target and renames it, so an interrupted
// or failed write never leaves a partial file under the final name.
#include <cstdint>
#include <string>

#include "videt/image.hpp"

namespace videt {

// A decoded image at its native sample depth: 8-bit files give values 0..255, 16-bit 0..65535.
struct DecodedImage {
    ImageU16 samples;
    int bit_depth = 8;  // 8 or 16
};

// PNG, JPEG or PNM, chosen by the file's signature (not its name: a JPEG starts FF D8 FF).
// A JPEG decodes as cv::imread decodes it with the same libjpeg-turbo (the accurate integer
// IDCT, fancy chroma upsampling): a gray JPEG to 1 channel, any other to RGB, 8 bit. Every
// libjpeg warning (data ending early, a corrupt segment) is an error, never a gray-filled
// picture; CMYK JPEGs are refused; EXIF orientation is not applied (the pixels as stored).
DecodedImage read_image(const std::string& path);

// What read_image would give, from the header alone (nothing is decoded): size, channels
// (1 or 3: a palette counts as RGB, alpha is dropped) and bit depth (8 or 16).
struct ImageInfo {
    int width = 0, height = 0, channels = 0, bit_depth = 0;
};
ImageInfo read_image_info(const std::string& path);

// The two views of a rectified pair, checked from their headers before either is decoded:
// the same size (else videt::Error naming `right`) and at most max_pixels each (else naming
// `left`). Returns the left view's header.
ImageInfo check_stereo_pair_files(const std::string& left, const std::string& right, std::int64_t max_pixels);
// Any readable PNG/JPEG/PNM as 8-bit gray: RGB goes through to_gray (the same for a colour
// JPEG as for a PNG of its decoded pixels), 16-bit keeps its high byte.
ImageU8 read_gray8(const std::string& path);
// Any readable PNG/JPEG/PNM as 8-bit with its own channels (1 or 3).
ImageU8 read_image8(const std::string& path);

void write_png(const std::string& path, const ImageU8& image);   // 1 or 3 channels
void write_png(const std::string& path, const ImageU16& image);  // 16-bit, 1 or 3 channels
enum class PnmEncoding { binary, ascii };
void write_pnm(const std::string& path, const ImageU8& image, PnmEncoding encoding = PnmEncoding::binary);
void write_pnm(const std::string& path, const ImageU16& image, PnmEncoding encoding = PnmEncoding::binary);

ImageF32 read_pfm(const std::string& path);  // rows returned top-to-bottom
void write_pfm(const std::string& path, const ImageF32& image);  // little endian, 1 or 3 channels

// Depth maps. `videt stereo --depth` writes depth in mm as a PFM like any other, and tags it with
// a side file, depth_tag_path(PFM) = "PFM.json": {"videt_map": "depth", "unit": "mm", ...,
// "pfm_bytes", "pfm_fnv1a64"} (the PFM's size and FNV-1a 64-bit hash). The PFM itself stays
// standard: PFM has no comment syntax, and a comment line in its header stops cv::imread and
// the readers that take the header's three lines as they are (docs/cameras.md).
std::string depth_tag_path(const std::string& pfm_path);
// Writes the PFM, then its tag (each atomically); throws videt::Error naming `path`.
void write_depth_pfm(const std::string& path, const ImageF32& depth_mm);
// Whether the PFM at `path` is tagged a depth map: false without a tag (or with a JSON side file
// that is not a videt tag); throws videt::Error naming the PFM when the tag was written for other
// bytes than the file now holds (a PFM replaced since: not guessed at).
bool is_tagged_depth_map(const std::string& path);
// Throws videt::Error, one line naming the file, when it is a tagged depth map: "PATH: is a depth
// map (mm), written by videt stereo --depth (...); give the disparity map (videt stereo -o)".
void check_not_depth_map(const std::string& path);

// A disparity map in px: a 1-channel PFM as it is (+inf or NaN: invalid), or a gray 8/16-bit
// PNG/PNM (Middlebury's ground-truth convention) with disparity = value / disparity_scale and
// 0 = invalid (+inf). The kind is told by the file's signature. A PFM tagged a depth map
// (check_not_depth_map) and a JPEG (lossy) are refused. A PNG/PNM needs disparity_scale > 0:
// otherwise it throws videt::ParameterError naming `disparity_scale`.
ImageF32 read_disparity(const std::string& path, double disparity_scale);

}  // namespace videt
