#include "master/store/report_images.h"

#include <cstdlib>
#include <filesystem>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "common/run_program.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;

constexpr int kPicturesPerRun = 12;

// molecube-view's argv, under xvfb-run when there is no X display.
std::vector<std::string> ViewCommand(std::vector<std::string> arguments) {
  std::vector<std::string> argv;
  // NOLINTNEXTLINE(concurrency-mt-unsafe): no setenv
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0')
    argv = {"xvfb-run", "-a", "-s", "-screen 0 1280x1024x24"};
  argv.push_back(SiblingExecutable("molecube-view"));
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  return argv;
}

}  // namespace

bool WriteImages(const std::string& run_dir, const std::string& out_dir, int last_generation,
                 int every) {
  const fs::path images = fs::path(out_dir) / "images";
  fs::create_directories(images);
  if (access(SiblingExecutable("molecube-view").c_str(), X_OK) != 0) {
    spdlog::error(
        "report --images needs molecube-view beside molecube-master ({}): install the "
        "molecube-evo-viewer package, or build with the viewer",
        SiblingExecutable("molecube-view"));
    return false;
  }
  if (every <= 0)
    every = std::max(1, (last_generation + kPicturesPerRun) / kPicturesPerRun);
  std::vector<int> generations;
  for (int g = 0; g <= last_generation; g += every)
    generations.push_back(g);
  if (generations.back() != last_generation)
    generations.push_back(last_generation);
  std::vector<std::string> pictures;
  const std::string log = (images / "render.log").string();
  for (const int g : generations) {
    const fs::path png = images / fmt::format("gen-{:04}.png", g);
    pictures.push_back(png.string());
    if (fs::exists(png))
      continue;
    const int rc = RunProgram(
        ViewCommand({"--run-dir", run_dir, "--generation", std::to_string(g), "--png", png.string(),
                     "--width", "480", "--height", "360", "--log-level", "warn"}),
        log);
    if (rc != 0 || !fs::exists(png)) {
      spdlog::error(
          "molecube-view could not draw generation {} (exit {}; see {}); is xvfb-run "
          "installed? deploy/bootstrap.sh installs it",
          g, rc, log);
      return false;
    }
  }
  // DejaVu (fonts-dejavu-core): montage's default font, Helvetica, is not on Debian.
  std::vector<std::string> montage = {"montage", "-font",      "DejaVu-Sans", "-label",
                                      "%t",      "-pointsize", "14"};
  montage.insert(montage.end(), pictures.begin(), pictures.end());
  const std::string sheet = (images / "contact-sheet.png").string();
  for (const char* a : {"-tile", "4x", "-geometry", "+6+6", "-background", "white"})
    montage.emplace_back(a);
  montage.push_back(sheet);
  if (RunProgram(montage, log) != 0) {
    spdlog::error(
        "ImageMagick's montage could not make {} (see {}); deploy/bootstrap.sh installs "
        "imagemagick",
        sheet, log);
    return false;
  }
  spdlog::info("drew {} picture(s) into {} (every {} generation(s)) and contact-sheet.png",
               pictures.size(), images.string(), every);
  return true;
}

}  // namespace molecube
