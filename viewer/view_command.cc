#include "viewer/view_command.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include <CLI/CLI.hpp>
#include <GL/freeglut.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "common/config.h"
#include "common/genome_file.h"
#include "common/logging.h"
#include "common/physics_version.h"
#include "common/text_format.h"
#include "common/validity.h"
#include "master/store/run_creatures.h"
#include "viewer/image_output.h"
#include "viewer/renderer.h"
#include "worker/sim/replay/recording.h"

namespace molecube::view {
namespace {

namespace fs = std::filesystem;

struct Subject {
  Genome genome;
  SimConfig config;
  int trial = 0;                          // the one replayed
  std::optional<double> stored_fitness;   // of that trial
  int physics_version = kPhysicsVersion;  // the stored fitness's
  std::string label;
};

int CheckTrial(int trial, const SimConfig& config, const std::string& source) {
  if (trial < 0 || trial >= config.trials.count) {
    throw InputError(fmt::format("--trial {}: {} has trials 0-{} (sim config trials.count = {})",
                                 trial, source, config.trials.count - 1, config.trials.count));
  }
  return trial;
}

// Throws InputError or StoreError with what was wrong.
Subject Load(const Options& o) {
  Subject s;
  if (!o.run_dir.empty()) {
    const RunCreature found = LoadRunCreature(o.run_dir, {o.generation, o.rank, o.id, o.cell});
    s.config = found.sim;
    s.genome = found.individual.genome;
    s.label = found.label;
    s.physics_version = found.physics_version;
    if (s.physics_version != kPhysicsVersion) {
      spdlog::warn("{} was made under physics version {}; this build simulates version {}",
                   o.run_dir, s.physics_version, kPhysicsVersion);
    }
    s.trial = CheckTrial(o.trial, s.config, o.run_dir);
    const std::vector<EvaluationResult>& trials = found.individual.result->trials;
    s.stored_fitness = static_cast<size_t>(s.trial) < trials.size()
                           ? trials[static_cast<size_t>(s.trial)].fitness
                           : found.individual.result->fitness;
    return s;
  }
  s.config = o.sim_config_path.empty() ? SimConfig{} : LoadSimConfigFile(o.sim_config_path);
  const CreatureFile file = LoadCreatureFile(o.genome_path, s.config.max_modules);
  s.genome = file.genome;
  s.physics_version = file.physics_version;
  s.label = o.genome_path;
  if (file.sim_config && o.sim_config_path.empty()) {
    s.config = *file.sim_config;
    s.trial = CheckTrial(o.trial, s.config, o.genome_path);
    // A creature file made by report says what each trial scored.
    if (static_cast<size_t>(s.trial) < file.trial_fitness.size()) {
      s.stored_fitness = file.trial_fitness[static_cast<size_t>(s.trial)];
    } else if (s.config.trials.count == 1) {
      s.stored_fitness = file.fitness;
    }
  } else {
    s.trial = CheckTrial(o.trial, s.config, o.genome_path);
  }
  return s;
}

// Prints what the replay scored; false when it differs from the stored
// fitness under the same physics version (under another, the version says
// why, and the exit code is 0, as molecube-sim's is).
bool ReportFitness(const Subject& subject, const Recording& recording) {
  const EvaluationResult& r = recording.result;
  const std::string trial =
      subject.config.trials.count > 1
          ? fmt::format(" trial {} of {}", subject.trial, subject.config.trials.count)
          : "";
  std::cout << fmt::format("{}{}: fitness {} ({}{}), {} steps\n", subject.label, trial, r.fitness,
                           StatusName(r.status), r.reason.empty() ? "" : ": " + r.reason, r.steps);
  if (!subject.stored_fitness)
    return true;
  if (std::bit_cast<uint64_t>(*subject.stored_fitness) == std::bit_cast<uint64_t>(r.fitness)) {
    std::cout << "the replay matches the stored fitness bit for bit\n";
    return true;
  }
  std::cout << fmt::format("THE REPLAY DIFFERS from the stored fitness {} ({})\n",
                           *subject.stored_fitness, StoredFitnessMismatch(subject.physics_version));
  return subject.physics_version != kPhysicsVersion;
}

void OpenContext(int* argc, char** argv, int width, int height, const std::string& title) {
  glutInit(argc, argv);
  glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);
  glutInitWindowSize(width, height);
  glutSetOption(GLUT_ACTION_ON_WINDOW_CLOSE, GLUT_ACTION_GLUTMAINLOOP_RETURNS);
  glutCreateWindow(title.c_str());
}

int Headless(const Options& o, const Subject& subject, const Recording& recording) {
  const Renderer renderer(recording);
  const OrbitCamera camera = renderer.FramingCamera();
  auto render = [&](int frame, const std::string& path) {
    renderer.Draw(frame, camera, o.width, o.height, "");
    WritePng(path, ReadBackBuffer(o.width, o.height), o.width, o.height);
  };
  if (!o.png.empty()) {
    render(recording.FrameAt(
               o.at.value_or(recording.Seconds(static_cast<int>(recording.frames.size()) - 1))),
           o.png);
    std::cout << "wrote " << o.png << "\n";
  }
  const bool animation = !o.gif.empty() || !o.mp4.empty();
  if (!o.frames_dir.empty() || animation) {
    const fs::path dir = o.frames_dir.empty()
                             ? fs::temp_directory_path() / fmt::format("molecube-view-{}", getpid())
                             : fs::path(o.frames_dir);
    fs::create_directories(dir);
    const double duration = recording.Seconds(static_cast<int>(recording.frames.size()) - 1);
    int written = 0;
    for (double t = 0; t <= duration + 1e-9; t += 1.0 / o.fps) {
      render(recording.FrameAt(t), (dir / fmt::format("frame_{:05d}.png", written++)).string());
    }
    if (!o.gif.empty())
      AssembleGif(dir.string(), o.fps, o.gif);
    if (!o.mp4.empty())
      AssembleMp4(dir.string(), o.fps, o.mp4);
    if (o.frames_dir.empty())
      fs::remove_all(dir);
    std::cout << fmt::format("wrote {} frames at {} fps{}{}{}\n", written, o.fps,
                             o.frames_dir.empty() ? "" : " into " + o.frames_dir,
                             o.gif.empty() ? "" : ", " + o.gif, o.mp4.empty() ? "" : ", " + o.mp4);
  }
  return ReportFitness(subject, recording) ? 0 : 1;
}

// The window: state shared with freeglut's C callbacks.
struct Window {
  const Subject* subject = nullptr;
  const Recording* recording = nullptr;
  std::unique_ptr<Renderer> renderer;
  OrbitCamera camera;
  double position = 0;  // frames, fractional
  double speed = 1;
  bool paused = false, follow = true, reported = false;
  int width = 960, height = 600;
  int drag_button = -1, drag_x = 0, drag_y = 0;
  bool matches = true;
};
Window* g_window = nullptr;

int LastFrame() {
  return static_cast<int>(g_window->recording->frames.size()) - 1;
}

void Display() {
  Window& w = *g_window;
  const int frame = std::clamp(static_cast<int>(w.position), 0, LastFrame());
  if (w.follow)
    w.camera.target = w.renderer->FollowTarget(frame);
  const std::string status = fmt::format("{}speed x{}{}", w.paused ? "paused   " : "", w.speed,
                                         w.follow ? "   following" : "");
  w.renderer->Draw(frame, w.camera, w.width, w.height, status);
  glutSwapBuffers();
}

void Tick(int) {
  Window& w = *g_window;
  if (!w.paused)
    w.position = std::min<double>(w.position + w.speed * w.recording->config.time_step_s * 60.0,
                                  LastFrame());
  if (!w.reported && static_cast<int>(w.position) >= LastFrame()) {
    w.reported = true;
    w.matches = ReportFitness(*w.subject, *w.recording);
  }
  glutPostRedisplay();
  glutTimerFunc(16, Tick, 0);  // ~60 Hz: one simulated step per frame at speed 1
}

void Keyboard(unsigned char key, int, int) {
  Window& w = *g_window;
  switch (key) {
    case ' ':
      w.paused = !w.paused;
      break;
    case '.':
      w.paused = true;
      w.position = std::min<double>(static_cast<int>(w.position) + 1, LastFrame());
      break;
    case ',':
      w.paused = true;
      w.position = std::max(0, static_cast<int>(w.position) - 1);
      break;
    case 'r':
      w.position = 0;
      break;
    case '+':
    case '=':
      w.speed = std::min(16.0, w.speed * 2);
      break;
    case '-':
      w.speed = std::max(1.0 / 16, w.speed / 2);
      break;
    case 'f':
      w.follow = !w.follow;
      break;
    case 'q':
    case 27:
      glutLeaveMainLoop();
      break;
    default:
      break;
  }
}

void Mouse(int button, int state, int x, int y) {
  Window& w = *g_window;
  if (button == 3 || button == 4) {  // the wheel
    if (state == GLUT_DOWN)
      w.camera.Zoom(button == 3 ? 0.9 : 1.1);
    return;
  }
  w.drag_button = state == GLUT_DOWN ? button : -1;
  w.drag_x = x;
  w.drag_y = y;
}

void Motion(int x, int y) {
  Window& w = *g_window;
  const int dx = x - w.drag_x, dy = y - w.drag_y;
  w.drag_x = x;
  w.drag_y = y;
  if (w.drag_button == GLUT_LEFT_BUTTON)
    w.camera.Orbit(-0.4 * dx, 0.3 * dy);
  if (w.drag_button == GLUT_RIGHT_BUTTON)
    w.camera.Zoom(1.0 + 0.01 * dy);
}

void Reshape(int width, int height) {
  g_window->width = width;
  g_window->height = std::max(1, height);
}

int Interactive(const Options& o, const Subject& subject, const Recording& recording) {
  Window w;
  w.subject = &subject;
  w.recording = &recording;
  w.renderer = std::make_unique<Renderer>(recording);
  w.camera = w.renderer->FramingCamera();
  w.camera.distance_m = std::min(w.camera.distance_m, 1.5);
  w.speed = o.speed;
  w.width = o.width;
  w.height = o.height;
  g_window = &w;
  glutDisplayFunc(Display);
  glutReshapeFunc(Reshape);
  glutKeyboardFunc(Keyboard);
  glutMouseFunc(Mouse);
  glutMotionFunc(Motion);
  glutTimerFunc(16, Tick, 0);
  std::cout << kKeys << "\n";
  glutMainLoop();
  if (!w.reported)
    w.matches = ReportFitness(subject, recording);
  g_window = nullptr;
  return w.matches ? 0 : 1;
}

// The flags, into o.
}  // namespace

void AddOptions(CLI::App& app, Options* o) {
  app.add_option("GENOME", o->genome_path,
                 "a genome file (protobuf text or JSON) or a creature file (genome and sim config, "
                 "as report's best.pbtxt)");
  app.add_option(
      "--sim-config", o->sim_config_path,
      "with GENOME: the simulation config (default: the creature file's, else the defaults)");
  app.add_option(
      "--trial", o->trial,
      "replay this trial of a robust evaluation (0, the default, is the nominal physics)");
  app.add_option("--run-dir", o->run_dir,
                 "a run: shows the best of its last generation unless told");
  app.add_option("--rank", o->rank, "with --run-dir: this rank (0 = best)");
  app.add_option("--generation", o->generation,
                 "with --run-dir: of this generation (default: the last)");
  app.add_option("--id", o->id, "with --run-dir: the individual with this id");
  app.add_option("--cell", o->cell,
                 "with --run-dir of a MAP-Elites run: the elite of the cell with these bins, "
                 "one per axis, e.g. 3,2 (report's archive.csv lists them)");
  app.add_option("--png", o->png, "headless: render one frame into this PNG file");
  app.add_option("--at", o->at, "with --png: the time of the frame (s; default: the end)");
  app.add_option("--frames", o->frames_dir,
                 "headless: every frame into this folder (frame_00000.png ...)");
  app.add_option("--fps", o->fps, "frames per second of --frames, --gif, --mp4")
      ->check(CLI::Range(1.0, 240.0));
  app.add_option("--gif", o->gif, "headless: an animated GIF (ImageMagick)");
  app.add_option("--mp4", o->mp4, "headless: an MP4 video (ffmpeg, if installed)");
  app.add_option("--width", o->width, "image width (pixels)")->check(CLI::Range(64, 8192));
  app.add_option("--height", o->height, "image height (pixels)")->check(CLI::Range(64, 8192));
  app.add_option("--speed", o->speed, "window: replay speed (1 = real time)")
      ->check(CLI::Range(1.0 / 16, 16.0));
  app.add_option("--log-level", o->log_level, "trace, debug, info, warn, error or off");
}

namespace {

// "" when the flags name one creature, else why not.
std::string FlagsError(const Options& o) {
  if (o.genome_path.empty() == o.run_dir.empty())
    return "give a GENOME file or --run-dir DIR (see --help)";
  if (o.run_dir.empty() && (o.rank || o.id || o.generation || !o.cell.empty()))
    return "--rank, --id, --cell and --generation need --run-dir";
  if ((o.id || !o.cell.empty()) && (o.rank || o.generation || (o.id && !o.cell.empty())))
    return "--id and --cell each name one individual; give one, without --rank and --generation";
  return "";
}

}  // namespace

int Run(int& argc, char** argv, const Options& o) {
  if (const std::string error = FlagsError(o); !error.empty()) {
    std::cerr << "molecube-view: " << error << "\n";
    return 2;
  }
  Subject subject;
  try {
    molecube::SetUpLogging(o.log_level);
    subject = Load(o);
  } catch (const std::exception& e) {
    std::cerr << "molecube-view: " << e.what() << "\n";
    return 2;
  }
  if (const molecube::Validity v =
          molecube::CheckGenome(subject.genome, subject.config.Limits(), subject.config.controller);
      !v.ok()) {
    std::cerr << "molecube-view: " << subject.label << ": not a valid creature: " << v.Message()
              << "\n";
    return 1;
  }
  // NOLINTNEXTLINE(concurrency-mt-unsafe): no setenv
  if (std::getenv("DISPLAY") == nullptr) {
    std::cerr << "molecube-view: no X display (DISPLAY is not set); for images without a screen "
                 "run it under Xvfb: xvfb-run -a molecube-view ...\n";
    return 2;
  }
  const Recording recording =
      molecube::replay::Record(subject.genome, subject.config, subject.trial);
  try {
    OpenContext(&argc, argv, o.width, o.height, "molecube-view: " + subject.label);
    const bool headless =
        !o.png.empty() || !o.frames_dir.empty() || !o.gif.empty() || !o.mp4.empty();
    return headless ? Headless(o, subject, recording) : Interactive(o, subject, recording);
  } catch (const std::exception& e) {
    std::cerr << "molecube-view: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace molecube::view
