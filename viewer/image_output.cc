#include "viewer/image_output.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <system_error>

#include <GL/gl.h>
#include <fmt/format.h>
#include <png.h>

namespace molecube::view {

std::vector<unsigned char> ReadBackBuffer(int width, int height) {
  std::vector<unsigned char> bottom_up(static_cast<size_t>(width) * height * 3);
  glFinish();
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, bottom_up.data());
  std::vector<unsigned char> top_down(bottom_up.size());
  const size_t row = static_cast<size_t>(width) * 3;
  for (int y = 0; y < height; ++y) {
    std::memcpy(&top_down[static_cast<size_t>(y) * row],
                &bottom_up[static_cast<size_t>(height - 1 - y) * row], row);
  }
  return top_down;
}

void WritePng(const std::string& path, const std::vector<unsigned char>& rgb, int width,
              int height) {
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "wb"), std::fclose);
  if (!file)
    throw std::runtime_error(
        fmt::format("{}: cannot write: {}", path, std::generic_category().message(errno)));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(fmt::format("{}: PNG encoding failed", path));
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) {
    png_write_row(png, &rgb[static_cast<size_t>(y) * width * 3]);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

namespace {

void RunTool(const std::string& command, const char* tool, const char* package) {
  // NOLINTNEXTLINE(concurrency-mt-unsafe): the viewer's one thread
  if (std::system(fmt::format("command -v {} >/dev/null 2>&1", tool).c_str()) != 0) {
    throw std::runtime_error(fmt::format("{} is not installed (Debian package {})", tool, package));
  }
  // NOLINTNEXTLINE(concurrency-mt-unsafe): the viewer's one thread
  if (const int rc = std::system(command.c_str()); rc != 0) {
    throw std::runtime_error(fmt::format("{} failed (exit {}): {}", tool, rc, command));
  }
}

}  // namespace

void AssembleGif(const std::string& frames_dir, double fps, const std::string& output) {
  const int delay = static_cast<int>(std::lround(100.0 / fps));  // in 1/100 s
  RunTool(fmt::format("convert -delay {} -loop 0 '{}'/frame_*.png '{}'", delay, frames_dir, output),
          "convert", "imagemagick");
}

void AssembleMp4(const std::string& frames_dir, double fps, const std::string& output) {
  RunTool(fmt::format("ffmpeg -loglevel error -y -framerate {} -i '{}'/frame_%05d.png -pix_fmt "
                      "yuv420p -vf 'scale=trunc(iw/2)*2:trunc(ih/2)*2' '{}'",
                      fps, frames_dir, output),
          "ffmpeg", "ffmpeg");
}

}  // namespace molecube::view
