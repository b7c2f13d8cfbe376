#include "dataset/image_file.hpp"

#include <cstdio>  // before jpeglib.h, which uses FILE and size_t without including them
#include <cstring>

#include <jpeglib.h>
#include <libdeflate.h>
// jerror.h after jpeglib.h: the message codes (JWRN_JPEG_EOF, ...).
#include <jerror.h>
#include <png.h>

#include <array>
#include <cerrno>
#include <csetjmp>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "core/input_error.hpp"

// Error handling with C libraries: libpng and libjpeg report errors by longjmp to a setjmp
// point. A longjmp is well-defined in C++ only when it would skip no non-trivial destructor,
// so each decoding function below keeps its C++ objects (the file guard) outside the part a
// longjmp can leave, creates nothing with a destructor between setjmp and the library calls,
// and turns the jump into an InputError only after it landed.

namespace slamtune::dataset {
namespace {

constexpr std::array<unsigned char, 8> kPngSignature{0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
constexpr std::array<unsigned char, 3> kJpegSignature{0xFF, 0xD8, 0xFF};

class OpenFile {
 public:
  OpenFile(const std::filesystem::path& file, const char* mode)
      : handle_(std::fopen(file.c_str(), mode)) {}
  ~OpenFile() {
    if (handle_ != nullptr) std::fclose(handle_);
  }
  OpenFile(const OpenFile&) = delete;
  OpenFile& operator=(const OpenFile&) = delete;
  std::FILE* get() const { return handle_; }
  // Closes now and says whether everything buffered reached the file.
  bool close() {
    const bool ok = std::fclose(handle_) == 0;
    handle_ = nullptr;
    return ok;
  }

 private:
  std::FILE* handle_;
};

enum class Format { png, jpeg, other };

Format sniff(std::FILE* in) {
  std::array<unsigned char, 8> head{};
  const std::size_t got = std::fread(head.data(), 1, head.size(), in);
  std::rewind(in);
  if (got == head.size() && std::memcmp(head.data(), kPngSignature.data(), 8) == 0)
    return Format::png;
  if (got >= 3 && std::memcmp(head.data(), kJpegSignature.data(), 3) == 0) return Format::jpeg;
  return Format::other;
}

[[noreturn]] void unreadable(const std::filesystem::path& file, const std::string& why) {
  throw InputError(file.string(), 0, "unreadable image: " + why);
}

void check_destination(const std::filesystem::path& file, const PixelDestination& d, int width) {
  if (d.first_row == nullptr || d.row_stride < static_cast<std::size_t>(width))
    throw InputError(file.string(), 0, "internal: no room to decode this image into");
}

// ---- PNG, fast path -----------------------------------------------------------------------

// KITTI's images and synth's are 8-bit grey, non-interlaced PNGs. For those, inflating the
// image data in one call of libdeflate (about twice as fast as zlib's streaming inflate) and
// undoing the row filters here halves the decoding time, which stvo pays for every frame.
// Anything else, or anything unexpected (bad CRC, truncation, odd chunks), returns false and
// goes to libpng, which decodes it or words the error.

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

std::uint8_t paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return static_cast<std::uint8_t>(pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
}

// Undoes PNG filter `type` of one row of grey bytes (one byte per pixel) into `out`.
bool unfilter_row(int type, const std::uint8_t* in, const std::uint8_t* above, std::uint8_t* out,
                  std::size_t width) {
  switch (type) {
    case 0:
      std::memcpy(out, in, width);
      return true;
    case 1:
      out[0] = in[0];
      for (std::size_t x = 1; x < width; ++x)
        out[x] = static_cast<std::uint8_t>(in[x] + out[x - 1]);
      return true;
    case 2:
      for (std::size_t x = 0; x < width; ++x) out[x] = static_cast<std::uint8_t>(in[x] + above[x]);
      return true;
    case 3:
      out[0] = static_cast<std::uint8_t>(in[0] + (above[0] >> 1));
      for (std::size_t x = 1; x < width; ++x)
        out[x] = static_cast<std::uint8_t>(in[x] + ((out[x - 1] + above[x]) >> 1));
      return true;
    case 4:
      out[0] = static_cast<std::uint8_t>(in[0] + above[0]);  // paeth(0, b, 0) = b
      for (std::size_t x = 1; x < width; ++x)
        out[x] = static_cast<std::uint8_t>(in[x] + paeth(out[x - 1], above[x], above[x - 1]));
      return true;
    default:
      return false;
  }
}

bool read_png_grey8_fast(std::FILE* in, const AllocatePixels& allocate,
                         const std::filesystem::path& file) {
  // Buffers kept per thread: fresh allocations of this size are mmap'ed and page-faulted on
  // every call, which cost as much as the decoding itself.
  thread_local std::vector<unsigned char> bytes, compressed;
  thread_local std::vector<std::uint8_t> filtered;
  if (std::fseek(in, 0, SEEK_END) != 0) return false;
  const long size = std::ftell(in);
  std::rewind(in);
  if (size < 8 + 25 + 12) return false;
  bytes.resize(static_cast<std::size_t>(size));
  if (std::fread(bytes.data(), 1, bytes.size(), in) != bytes.size()) return false;
  std::rewind(in);  // for libpng, should this path give up
  std::size_t at = 8;
  std::uint32_t width = 0, height = 0;
  compressed.clear();
  bool ended = false;
  while (!ended) {
    if (at + 12 > bytes.size()) return false;
    const std::uint32_t length = be32(&bytes[at]);
    if (length > bytes.size() - at - 12) return false;
    const unsigned char* type = &bytes[at + 4];
    const unsigned char* data = type + 4;
    const bool critical = (type[0] & 0x20) == 0;
    if (critical && libdeflate_crc32(0, type, length + 4) != be32(data + length)) return false;
    if (std::memcmp(type, "IHDR", 4) == 0) {
      if (at != 8 || length != 13) return false;
      width = be32(data);
      height = be32(data + 4);
      // bit depth 8, colour type 0 (grey), compression 0, filter 0, interlace 0
      if (data[8] != 8 || data[9] != 0 || data[10] != 0 || data[11] != 0 || data[12] != 0)
        return false;
      if (width == 0 || height == 0 || width > (1u << 20) || height > (1u << 20)) return false;
    } else if (std::memcmp(type, "IDAT", 4) == 0) {
      compressed.insert(compressed.end(), data, data + length);
    } else if (std::memcmp(type, "IEND", 4) == 0) {
      ended = true;
    } else if (critical) {
      return false;  // PLTE or an unknown critical chunk: libpng decides
    }
    at += 12 + length;
  }
  if (width == 0 || compressed.empty()) return false;
  const std::size_t row_bytes = width + 1;  // filter type byte + one byte per pixel
  filtered.resize(row_bytes * height);
  libdeflate_decompressor* inflater = libdeflate_alloc_decompressor();
  if (inflater == nullptr) return false;
  const libdeflate_result result = libdeflate_zlib_decompress(
      inflater, compressed.data(), compressed.size(), filtered.data(), filtered.size(), nullptr);
  libdeflate_free_decompressor(inflater);
  if (result != LIBDEFLATE_SUCCESS) return false;
  for (std::uint32_t y = 0; y < height; ++y)
    if (filtered[y * row_bytes] > 4) return false;
  const PixelDestination destination = allocate(static_cast<int>(width), static_cast<int>(height));
  check_destination(file, destination, static_cast<int>(width));
  const std::vector<std::uint8_t> zero_row(width, 0);
  for (std::uint32_t y = 0; y < height; ++y) {
    std::uint8_t* out = destination.first_row + y * destination.row_stride;
    const std::uint8_t* above =
        y == 0 ? zero_row.data() : destination.first_row + (y - 1) * destination.row_stride;
    unfilter_row(filtered[y * row_bytes], &filtered[y * row_bytes + 1], above, out, width);
  }
  return true;
}

// ---- PNG -------------------------------------------------------------------------------

struct PngMessages {
  std::jmp_buf jump;
  char error[200];
};

void png_error_to_jump(png_structp png, png_const_charp message) {
  auto* messages = static_cast<PngMessages*>(png_get_error_ptr(png));
  std::snprintf(messages->error, sizeof messages->error, "%s", message);
  std::longjmp(messages->jump, 1);  // to the setjmp of the function using this decoder
}

void png_ignore_warning(png_structp, png_const_charp) {}

void read_png(std::FILE* in, const std::filesystem::path& file, const AllocatePixels& allocate) {
  PngMessages messages{};
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &messages, png_error_to_jump,
                                           png_ignore_warning);
  if (png == nullptr) unreadable(file, "out of memory for the PNG decoder");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    unreadable(file, "out of memory for the PNG decoder");
  }
  PixelDestination destination;
  if (setjmp(messages.jump)) {
    png_destroy_read_struct(&png, &info, nullptr);
    unreadable(file, std::string("PNG decoding failed (") + messages.error + ")");
  }
  png_init_io(png, in);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  const int colour = png_get_color_type(png, info);
  // Transforms to 8-bit grey, values as stored (no gamma correction, like KITTI's readers).
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8)
    png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_bit_depth(png, info) == 16) png_set_scale_16(png);
  if ((colour & PNG_COLOR_MASK_ALPHA) != 0) png_set_strip_alpha(png);
  if ((colour & PNG_COLOR_MASK_COLOR) != 0)
    png_set_rgb_to_gray_fixed(png, PNG_ERROR_ACTION_NONE, 29900, 58700);  // Rec. 601 luma
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_channels(png, info) != 1 || png_get_bit_depth(png, info) != 8)
    png_error(png, "cannot convert this PNG to 8-bit grey");
  try {
    destination = allocate(static_cast<int>(width), static_cast<int>(height));
    check_destination(file, destination, static_cast<int>(width));
  } catch (...) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw;
  }
  for (int pass = 0; pass < passes; ++pass)
    for (png_uint_32 y = 0; y < height; ++y)
      png_read_row(png, destination.first_row + y * destination.row_stride, nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
}

// ---- JPEG ------------------------------------------------------------------------------

struct JpegErrors {
  jpeg_error_mgr manager;  // first member: libjpeg hands back a pointer to it
  std::jmp_buf jump;
  char error[JMSG_LENGTH_MAX];
};

void jpeg_error_to_jump(j_common_ptr info) {
  auto* errors = reinterpret_cast<JpegErrors*>(info->err);
  info->err->format_message(info, errors->error);
  std::longjmp(errors->jump, 1);
}

// Warnings are mostly harmless (extraneous bytes, unknown markers) and pass silently; a file
// that ends early is an error, because libjpeg would fill the missing rows with grey.
void jpeg_warning_filter(j_common_ptr info, int level) {
  if (level < 0 && info->err->msg_code == JWRN_JPEG_EOF) jpeg_error_to_jump(info);
}

void read_jpeg(std::FILE* in, const std::filesystem::path& file, const AllocatePixels& allocate) {
  JpegErrors errors{};
  jpeg_decompress_struct info{};
  info.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = jpeg_error_to_jump;
  errors.manager.emit_message = jpeg_warning_filter;
  PixelDestination destination;
  if (setjmp(errors.jump)) {
    jpeg_destroy_decompress(&info);
    unreadable(file, std::string("JPEG decoding failed (") + errors.error + ")");
  }
  jpeg_create_decompress(&info);
  jpeg_stdio_src(&info, in);
  jpeg_read_header(&info, TRUE);
  info.out_color_space = JCS_GRAYSCALE;  // libjpeg keeps the luma plane of YCbCr files
  jpeg_start_decompress(&info);
  if (info.output_components != 1) ERREXIT(&info, JERR_CONVERSION_NOTIMPL);
  try {
    destination =
        allocate(static_cast<int>(info.output_width), static_cast<int>(info.output_height));
    check_destination(file, destination, static_cast<int>(info.output_width));
  } catch (...) {
    jpeg_destroy_decompress(&info);
    throw;
  }
  while (info.output_scanline < info.output_height) {
    JSAMPROW row = destination.first_row + info.output_scanline * destination.row_stride;
    jpeg_read_scanlines(&info, &row, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
}

// ---- PNG writing -----------------------------------------------------------------------

// The image data (IDAT) is prepared here: every row with the SUB filter (left-neighbour
// difference: smooth shading becomes small residuals, and one fixed filter spares a per-row
// filter search), the whole then compressed in one call of libdeflate at level 1. On noisy
// camera-like images that is about 35 % faster than zlib's Huffman-only deflate (3.3 against
// 4.3 ms per 1241x376 frame) for files about 10 % larger. libpng then writes the container:
// signature, IHDR, the IDAT and IEND, each with its CRC.

struct CompressorDeleter {
  void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};

// The zlib stream of the SUB-filtered rows into `stream` (resized to fit); false when out of
// memory.
bool compress_image_data(const std::uint8_t* pixels, int width, int height, std::size_t row_stride,
                         std::vector<std::uint8_t>& stream) {
  thread_local std::vector<std::uint8_t> filtered;
  thread_local std::unique_ptr<libdeflate_compressor, CompressorDeleter> compressor;
  if (!compressor) compressor.reset(libdeflate_alloc_compressor(1));
  if (!compressor) return false;
  const auto w = static_cast<std::size_t>(width);
  filtered.resize((w + 1) * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* in = pixels + static_cast<std::size_t>(y) * row_stride;
    std::uint8_t* out = filtered.data() + static_cast<std::size_t>(y) * (w + 1);
    out[0] = 1;  // filter type SUB
    out[1] = in[0];
    for (std::size_t x = 1; x < w; ++x) out[x + 1] = static_cast<std::uint8_t>(in[x] - in[x - 1]);
  }
  stream.resize(libdeflate_zlib_compress_bound(compressor.get(), filtered.size()));
  const std::size_t size = libdeflate_zlib_compress(compressor.get(), filtered.data(),
                                                    filtered.size(), stream.data(), stream.size());
  if (size == 0) return false;  // cannot happen with the bound's room
  stream.resize(size);
  return true;
}

// Returns an empty string on success, else libpng's message. Only trivially destructible
// objects live in this frame, so libpng's longjmp on error skips nothing.
std::string encode_png(std::FILE* out, int width, int height, const std::uint8_t* idat,
                       std::size_t idat_size) {
  PngMessages messages{};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &messages, png_error_to_jump,
                                            png_ignore_warning);
  if (png == nullptr) return "out of memory for the PNG encoder";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return "out of memory for the PNG encoder";
  }
  if (setjmp(messages.jump)) {
    png_destroy_write_struct(&png, &info);
    return messages.error;
  }
  png_init_io(png, out);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);  // signature and IHDR
  // The compressed rows as one IDAT chunk, then the end marker (png_write_end would insist on
  // libpng's own compressor having written the IDAT).
  png_write_chunk(png, reinterpret_cast<png_const_bytep>("IDAT"), idat, idat_size);
  png_write_chunk(png, reinterpret_cast<png_const_bytep>("IEND"), nullptr, 0);
  png_destroy_write_struct(&png, &info);
  return {};
}

}  // namespace

bool is_png_or_jpeg(const std::filesystem::path& file) {
  OpenFile in(file, "rb");
  return in.get() != nullptr && sniff(in.get()) != Format::other;
}

void read_gray_image(const std::filesystem::path& file, const AllocatePixels& allocate) {
  OpenFile in(file, "rb");
  if (in.get() == nullptr) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
      throw InputError(file.string(), 0, "missing image");
    unreadable(file, std::string("cannot open it (") + std::strerror(errno) + ")");
  }
  switch (sniff(in.get())) {
    case Format::png:
      if (!read_png_grey8_fast(in.get(), allocate, file)) read_png(in.get(), file, allocate);
      return;
    case Format::jpeg:
      read_jpeg(in.get(), file, allocate);
      return;
    case Format::other:
      unreadable(file, "neither a PNG nor a JPEG file");
  }
}

GrayImage read_gray_image(const std::filesystem::path& file) {
  GrayImage image;
  read_gray_image(file, [&image](int width, int height) {
    image.width = width;
    image.height = height;
    image.pixels.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    return PixelDestination{image.pixels.data(), static_cast<std::size_t>(width)};
  });
  return image;
}

void write_gray_png(const std::filesystem::path& file, const std::uint8_t* pixels, int width,
                    int height, std::size_t row_stride) {
  if (width <= 0 || height <= 0 || row_stride < static_cast<std::size_t>(width))
    throw InputError(file.string(), 0, "internal: cannot write an empty image");
  OpenFile out(file, "wb");
  if (out.get() == nullptr)
    throw InputError(file.string(), 0,
                     std::string("cannot create this image file (") + std::strerror(errno) +
                         "): is the folder writable?");
  thread_local std::vector<std::uint8_t> idat;
  const std::string error = compress_image_data(pixels, width, height, row_stride, idat)
                                ? encode_png(out.get(), width, height, idat.data(), idat.size())
                                : std::string("out of memory for the PNG encoder");
  const bool flushed = out.close();
  if (!error.empty() || !flushed) {
    std::error_code ignored;
    std::filesystem::remove(file, ignored);  // no half-written image left behind
    throw InputError(file.string(), 0,
                     "writing this image failed (" + (error.empty() ? "disk full?" : error) + ")");
  }
}

}  // namespace slamtune::dataset
