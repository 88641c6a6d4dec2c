// Frames out of the GL back buffer and into files: PNG (libpng), and an
// animation assembled from PNG frames by ImageMagick (GIF) or ffmpeg (MP4)
// when they are installed.
#pragma once

#include <string>
#include <vector>

namespace molecube::view {

// The back buffer of the current context, rows top first, RGB.
std::vector<unsigned char> ReadBackBuffer(int width, int height);

// Throws std::runtime_error naming the file on failure.
void WritePng(const std::string& path, const std::vector<unsigned char>& rgb, int width,
              int height);

// PNG frames (sorted by name in `dir`) into one animation; throws
// std::runtime_error when the tool is missing or fails.
void AssembleGif(const std::string& frames_dir, double fps, const std::string& output);
void AssembleMp4(const std::string& frames_dir, double fps, const std::string& output);

}  // namespace molecube::view
