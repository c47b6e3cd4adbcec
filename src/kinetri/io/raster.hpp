// Raster pictures for the animation: an RGB image with anti-aliased filled discs
// (coverage from the distance to the rim), rectangles (exact area coverage), lines and a
// 5x7 bitmap font for captions, no font files needed; and VideoEncoder, which pipes such
// images as raw RGB frames into ffmpeg. ffmpeg is optional: find_on_path tells whether
// it is there.
#pragma once

#include <sys/types.h>

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace kinetri::io {

/// Pixel (i, j) covers [i, i + 1] x [j, j + 1], j growing downwards.
class Raster {
 public:
  Raster(std::uint32_t width, std::uint32_t height, std::uint32_t background = 0xffffff);

  std::uint32_t width() const { return w_; }
  std::uint32_t height() const { return h_; }
  /// 0xRRGGBB of pixel (i, j).
  std::uint32_t pixel(std::uint32_t i, std::uint32_t j) const;
  /// Row-major RGB bytes, 3 per pixel: what ffmpeg's rawvideo rgb24 reads.
  const std::vector<std::uint8_t>& rgb() const { return rgb_; }
  /// A binary PPM (P6) of the image.
  std::string ppm() const;

  void fill_disc(double cx, double cy, double r, std::uint32_t rgb, double alpha = 1);
  void fill_rect(double x0, double y0, double x1, double y1, std::uint32_t rgb, double alpha = 1);
  /// The outline of a rectangle, `width` pixels wide, centred on its edges.
  void stroke_rect(double x0, double y0, double x1, double y1, double width, std::uint32_t rgb, double alpha = 1);
  void line(double x0, double y0, double x1, double y1, double width, std::uint32_t rgb, double alpha = 1);
  /// Text in the built-in 5x7 font, `scale` pixels per font pixel, top-left at (x, y).
  /// It knows digits, ". - + = e s t" and space (enough for "t = 1.25 s"); other
  /// characters are drawn as blanks.
  void text(std::int32_t x, std::int32_t y, const std::string& s, std::int32_t scale, std::uint32_t rgb);
  /// Width in pixels of text() output.
  static std::int32_t text_width(const std::string& s, std::int32_t scale) {
    return static_cast<std::int32_t>(s.size()) * 6 * scale;
  }

 private:
  void blend(std::int64_t i, std::int64_t j, std::uint32_t rgb, double a);
  std::uint32_t w_, h_;
  std::vector<std::uint8_t> rgb_;
};

/// The full path of an executable `name` in a PATH directory, or empty.
std::string find_on_path(const std::string& name);

/// Encodes rasters of one size into an H.264 MP4 by piping raw RGB into ffmpeg. The
/// video goes to FILE.tmp and is renamed to FILE when ffmpeg succeeds, so a stopped run
/// never leaves a truncated FILE. While it runs, SIGPIPE is ignored (a dead ffmpeg
/// becomes an error from add, not the end of the simulation).
class VideoEncoder {
 public:
  VideoEncoder() = default;
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;
  ~VideoEncoder();

  /// Starts `ffmpeg` (a path). width and height must be even (yuv420p). Returns an error or empty.
  [[nodiscard]] std::string start(const std::string& ffmpeg, const std::filesystem::path& file, std::uint32_t width,
                                  std::uint32_t height, double fps);
  [[nodiscard]] std::string add(const Raster& frame);
  /// Closes ffmpeg's input, waits for it and moves the video into place.
  [[nodiscard]] std::string finish();
  bool running() const { return pid_ > 0; }
  std::uint64_t frames() const { return frames_; }

 private:
  void stop();
  pid_t pid_ = -1;
  int fd_ = -1;
  std::filesystem::path file_, tmp_;
  std::uint32_t w_ = 0, h_ = 0;
  std::uint64_t frames_ = 0;
  struct sigaction old_pipe_ {};
};

}  // namespace kinetri::io
