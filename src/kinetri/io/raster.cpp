#include "kinetri/io/raster.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

extern char** environ;

namespace kinetri::io {
namespace {

// 5x7 glyphs, one byte per row, bit 4 the leftmost pixel.
struct Glyph {
  char c;
  std::uint8_t rows[7];
};
constexpr Glyph kFont[] = {
    {'0', {0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e}}, {'1', {0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e}},
    {'2', {0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f}}, {'3', {0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e}},
    {'4', {0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02}}, {'5', {0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e}},
    {'6', {0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e}}, {'7', {0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e}}, {'9', {0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c}}, {'-', {0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1f, 0x04, 0x04, 0x00}}, {'=', {0x00, 0x00, 0x1f, 0x00, 0x1f, 0x00, 0x00}},
    {'e', {0x00, 0x00, 0x0e, 0x11, 0x1f, 0x10, 0x0e}}, {'s', {0x00, 0x00, 0x0e, 0x10, 0x0e, 0x01, 0x1e}},
    {'t', {0x08, 0x08, 0x1c, 0x08, 0x08, 0x09, 0x06}},
};

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

// Length of [a, b] inside pixel span [k, k + 1].
double overlap(double a, double b, double k) { return std::max(0.0, std::min(b, k + 1) - std::max(a, k)); }

}  // namespace

Raster::Raster(std::uint32_t width, std::uint32_t height, std::uint32_t background)
    : w_(width), h_(height), rgb_(std::size_t(width) * height * 3) {
  for (std::size_t p = 0; p < rgb_.size(); p += 3) {
    rgb_[p] = (background >> 16) & 0xff;
    rgb_[p + 1] = (background >> 8) & 0xff;
    rgb_[p + 2] = background & 0xff;
  }
}

std::uint32_t Raster::pixel(std::uint32_t i, std::uint32_t j) const {
  const std::size_t p = (std::size_t(j) * w_ + i) * 3;
  return (std::uint32_t(rgb_[p]) << 16) | (std::uint32_t(rgb_[p + 1]) << 8) | rgb_[p + 2];
}

std::string Raster::ppm() const {
  std::string s = "P6\n" + std::to_string(w_) + " " + std::to_string(h_) + "\n255\n";
  s.append(reinterpret_cast<const char*>(rgb_.data()), rgb_.size());
  return s;
}

void Raster::blend(std::int64_t i, std::int64_t j, std::uint32_t rgb, double a) {
  if (i < 0 || j < 0 || i >= std::int64_t(w_) || j >= std::int64_t(h_) || !(a > 0)) return;
  a = std::min(a, 1.0);
  std::uint8_t* p = &rgb_[(std::size_t(j) * w_ + std::size_t(i)) * 3];
  const double c[3] = {double((rgb >> 16) & 0xff), double((rgb >> 8) & 0xff), double(rgb & 0xff)};
  for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(p[k] + a * (c[k] - p[k])));
}

void Raster::fill_disc(double cx, double cy, double r, std::uint32_t rgb, double alpha) {
  // Coverage of a pixel by the disc, from its centre's signed distance to the rim: exact
  // for a straight edge through the pixel, good to a few percent for r above 2 pixels.
  const std::int64_t i0 = std::int64_t(std::floor(cx - r - 1)), i1 = std::int64_t(std::ceil(cx + r + 1));
  const std::int64_t j0 = std::int64_t(std::floor(cy - r - 1)), j1 = std::int64_t(std::ceil(cy + r + 1));
  for (std::int64_t j = std::max<std::int64_t>(j0, 0); j <= std::min<std::int64_t>(j1, h_ - 1); ++j)
    for (std::int64_t i = std::max<std::int64_t>(i0, 0); i <= std::min<std::int64_t>(i1, w_ - 1); ++i) {
      const double d = std::hypot(i + 0.5 - cx, j + 0.5 - cy);
      blend(i, j, rgb, alpha * clamp01(r - d + 0.5));
    }
}

void Raster::fill_rect(double x0, double y0, double x1, double y1, std::uint32_t rgb, double alpha) {
  if (x1 < x0) std::swap(x0, x1);
  if (y1 < y0) std::swap(y0, y1);
  for (std::int64_t j = std::max<std::int64_t>(std::int64_t(std::floor(y0)), 0);
       j <= std::min<std::int64_t>(std::int64_t(std::ceil(y1)), h_ - 1); ++j)
    for (std::int64_t i = std::max<std::int64_t>(std::int64_t(std::floor(x0)), 0);
         i <= std::min<std::int64_t>(std::int64_t(std::ceil(x1)), w_ - 1); ++i)
      blend(i, j, rgb, alpha * overlap(x0, x1, double(i)) * overlap(y0, y1, double(j)));
}

void Raster::stroke_rect(double x0, double y0, double x1, double y1, double width, std::uint32_t rgb, double alpha) {
  const double h = width / 2;
  fill_rect(x0 - h, y0 - h, x1 + h, y0 + h, rgb, alpha);  // top
  fill_rect(x0 - h, y1 - h, x1 + h, y1 + h, rgb, alpha);  // bottom
  fill_rect(x0 - h, y0 + h, x0 + h, y1 - h, rgb, alpha);  // left, between the two
  fill_rect(x1 - h, y0 + h, x1 + h, y1 - h, rgb, alpha);  // right
}

void Raster::line(double x0, double y0, double x1, double y1, double width, std::uint32_t rgb, double alpha) {
  const double hw = width / 2, dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  const std::int64_t i0 = std::int64_t(std::floor(std::min(x0, x1) - hw - 1));
  const std::int64_t i1 = std::int64_t(std::ceil(std::max(x0, x1) + hw + 1));
  const std::int64_t j0 = std::int64_t(std::floor(std::min(y0, y1) - hw - 1));
  const std::int64_t j1 = std::int64_t(std::ceil(std::max(y0, y1) + hw + 1));
  for (std::int64_t j = std::max<std::int64_t>(j0, 0); j <= std::min<std::int64_t>(j1, h_ - 1); ++j)
    for (std::int64_t i = std::max<std::int64_t>(i0, 0); i <= std::min<std::int64_t>(i1, w_ - 1); ++i) {
      const double px = i + 0.5 - x0, py = j + 0.5 - y0;
      const double u = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      const double d = std::hypot(px - u * dx, py - u * dy);
      // A line thinner than a pixel is drawn one pixel wide with proportionally less ink.
      const double ink = std::min(1.0, width);
      blend(i, j, rgb, alpha * ink * clamp01(std::max(hw, 0.5) - d + 0.5));
    }
}

void Raster::text(std::int32_t x, std::int32_t y, const std::string& s, std::int32_t scale, std::uint32_t rgb) {
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Glyph* g = nullptr;
    for (const Glyph& cand : kFont)
      if (cand.c == s[k]) g = &cand;
    if (!g) continue;
    const std::int32_t gx = x + static_cast<std::int32_t>(k) * 6 * scale;
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col)
        if (g->rows[row] & (0x10 >> col))
          fill_rect(gx + col * scale, y + row * scale, gx + (col + 1) * scale, y + (row + 1) * scale, rgb);
  }
}

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path || name.empty()) return "";
  std::string p = path;
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = std::min(p.find(':', start), p.size());
    const std::string dir = end > start ? p.substr(start, end - start) : ".";  // an empty entry is the cwd
    const std::filesystem::path cand = std::filesystem::path(dir) / name;
    std::error_code ec;
    if (std::filesystem::is_regular_file(cand, ec) && ::access(cand.c_str(), X_OK) == 0) return cand.string();
    start = end + 1;
  }
  return "";
}

VideoEncoder::~VideoEncoder() {
  if (pid_ > 0) {
    stop();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);  // an unfinished video is no video
  }
}

void VideoEncoder::stop() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (pid_ > 0) {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  pid_ = -1;
  ::sigaction(SIGPIPE, &old_pipe_, nullptr);
}

std::string VideoEncoder::start(const std::string& ffmpeg, const std::filesystem::path& file, std::uint32_t width,
                                std::uint32_t height, double fps) {
  if (pid_ > 0) return "video encoder already running";
  if (width == 0 || height == 0 || width % 2 || height % 2) return "video size must be even (yuv420p)";
  file_ = file;
  tmp_ = file.string() + ".tmp";
  w_ = width;
  h_ = height;
  frames_ = 0;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return std::string("cannot create a pipe to ffmpeg: ") + std::strerror(errno);
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.17g", fps);
  const std::string tmp = tmp_.string();
  std::vector<std::string> args = {ffmpeg, "-y", "-hide_banner", "-loglevel", "error", "-f", "rawvideo",
                                   "-pix_fmt", "rgb24", "-video_size", size, "-framerate", rate, "-i", "pipe:0",
                                   "-c:v", "libx264", "-preset", "veryfast", "-pix_fmt", "yuv420p", "-crf", "20", "-movflags",
                                   "+faststart", "-f", "mp4", tmp};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);  // dup2 clears CLOEXEC on the copy
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  const int rc = ::posix_spawn(&pid_, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    pid_ = -1;
    return "cannot start " + ffmpeg + ": " + std::strerror(rc);
  }
  fd_ = fds[1];
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &old_pipe_);
  return "";
}

std::string VideoEncoder::add(const Raster& frame) {
  if (fd_ < 0) return "video encoder not running";
  if (frame.width() != w_ || frame.height() != h_) return "frame size differs from the video's";
  const std::uint8_t* p = frame.rgb().data();
  std::size_t left = frame.rgb().size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return "ffmpeg stopped reading frames (" + std::string(std::strerror(errno)) + "); see its messages above";
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  ++frames_;
  return "";
}

std::string VideoEncoder::finish() {
  if (pid_ <= 0) return "video encoder not running";
  ::close(fd_);
  fd_ = -1;
  int status = 0;
  pid_t r;
  while ((r = ::waitpid(pid_, &status, 0)) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  ::sigaction(SIGPIPE, &old_pipe_, nullptr);
  std::error_code ec;
  if (r < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(tmp_, ec);
    return "ffmpeg failed (" +
           (r >= 0 && WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status)) : std::string("killed")) +
           "); " + file_.string() + " not written";
  }
  std::filesystem::rename(tmp_, file_, ec);
  if (ec) return "cannot rename " + tmp_.string() + " to " + file_.string() + ": " + ec.message();
  return "";
}

}  // namespace kinetri::io
