#include "viewer/renderer.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <GL/freeglut.h>
#include <fmt/format.h>

#include "worker/sim/replay/upright_frame.h"

namespace molecube::view {

namespace {

void Colour(const Rgb& c) {
  glColor3ub(c[0], c[1], c[2]);
}

}  // namespace

Renderer::Renderer(const Recording& recording)
    : recording_(recording),
      upright_(replay::UprightFromWorld(recording)),
      meshes_(replay::BuildMeshes(recording.layout, recording.config.module_size_m)),
      // An eighth of a module: fine enough for a staircase's risers (a tenth
      // of a module) to stand up; 32 x 32 modules about the start.
      terrain_(replay::SampleTerrain(recording, 8, 16)) {}

OrbitCamera Renderer::FramingCamera() const {
  Eigen::Vector3d low = recording_.frames.front().com, high = low;
  for (const Frame& f : recording_.frames) {
    low = low.cwiseMin(f.com);
    high = high.cwiseMax(f.com);
    for (const Eigen::Isometry3d& box : f.box_poses) {
      low = low.cwiseMin(box.translation());
      high = high.cwiseMax(box.translation());
    }
  }
  if (recording_.marker) {
    low = low.cwiseMin(*recording_.marker);
    high = high.cwiseMax(*recording_.marker);
  }
  for (const sim::GoalSlot& slot : recording_.slots) {
    low = low.cwiseMin(slot.pose.translation());
    high = high.cwiseMax(slot.pose.translation());
  }
  // The body's reach around its centre of mass, from its assembly layout.
  double reach = recording_.config.module_size_m;
  for (const sim::Part& p : recording_.layout.parts) {
    reach = std::max(reach, (p.module_centre - recording_.frames.front().com).norm() +
                                recording_.config.module_size_m);
  }
  OrbitCamera camera;
  Eigen::Vector3d middle = (low + high) / 2;
  middle.z() = recording_.config.module_size_m;
  camera.target = upright_ * middle;
  const double span = (high - low).head<2>().norm() + 2 * reach;
  camera.distance_m = std::max(0.5, 0.95 * span);
  // A box goes ahead of the creature: seen more from the side, the
  // creature does not hide it.
  if (!recording_.box_sizes.empty())
    camera.yaw_deg = -10.0;
  return camera;
}

Eigen::Vector3d Renderer::FollowTarget(int frame) const {
  frame = std::clamp(frame, 0, static_cast<int>(recording_.frames.size()) - 1);
  const Eigen::Vector3d& com = recording_.frames[static_cast<size_t>(frame)].com;
  return upright_ * Eigen::Vector3d(com.x(), com.y(), recording_.config.module_size_m);
}

double Renderer::OnGround(double x, double y, double above) const {
  return (recording_.ground ? recording_.ground->Height(x, y) : 0.0) + above;
}

void Renderer::DrawTerrain() const {
  const TerrainSamples& m = terrain_;
  const int n = m.side;
  auto at = [&](int i, int j) {
    return m.Height(i, j);
  };
  const double top = std::max(1e-9, recording_.ground->MaxHeight());
  glEnable(GL_LIGHTING);
  glBegin(GL_QUADS);
  for (int j = 0; j + 1 < n; ++j) {
    for (int i = 0; i + 1 < n; ++i) {
      const double xa = m.x0 + i * m.step, xb = xa + m.step;
      const double ya = m.y0 + j * m.step, yb = ya + m.step;
      const Eigen::Vector3d normal = recording_.ground->Normal((xa + xb) / 2, (ya + yb) / 2);
      // Higher ground is lighter, so that steps and bumps read at a glance.
      const double shade = 0.75 + 0.25 * (at(i, j) + at(i + 1, j + 1)) / (2 * top);
      glColor3d(0.86 * shade, 0.83 * shade, 0.72 * shade);
      glNormal3d(normal.x(), normal.y(), normal.z());
      glVertex3d(xa, ya, at(i, j));
      glVertex3d(xb, ya, at(i + 1, j));
      glVertex3d(xb, yb, at(i + 1, j + 1));
      glVertex3d(xa, yb, at(i, j + 1));
    }
  }
  glEnd();
  glDisable(GL_LIGHTING);
  // One line per module length, following the ground.
  glColor3ub(150, 156, 140);
  for (int k = 0; k < n; k += m.per_module) {
    glBegin(GL_LINE_STRIP);
    for (int i = 0; i < n; ++i)
      glVertex3d(m.x0 + i * m.step, m.y0 + k * m.step, at(i, k) + 0.001);
    glEnd();
    glBegin(GL_LINE_STRIP);
    for (int j = 0; j < n; ++j)
      glVertex3d(m.x0 + k * m.step, m.y0 + j * m.step, at(k, j) + 0.001);
    glEnd();
  }
}

namespace {

// A box of these half edge lengths at this pose: its faces filled (lit),
// then its edges. alpha < 1: a ghost, its faces see-through.
void DrawBox(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half, const Rgb& fill,
             const Rgb& edge, double alpha) {
  auto corner = [&](int i) {
    return Eigen::Vector3d(pose * Eigen::Vector3d((i & 1) ? half.x() : -half.x(),
                                                  (i & 2) ? half.y() : -half.y(),
                                                  (i & 4) ? half.z() : -half.z()));
  };
  // Each face: its corners in winding order, and its outward normal.
  static constexpr int kFaces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                                       {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  static constexpr double kNormals[6][3] = {{-1, 0, 0}, {1, 0, 0},  {0, -1, 0},
                                            {0, 1, 0},  {0, 0, -1}, {0, 0, 1}};
  const bool ghost = alpha < 1;
  if (ghost) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
  }
  glEnable(GL_LIGHTING);
  glColor4ub(fill[0], fill[1], fill[2], static_cast<GLubyte>(std::lround(255 * alpha)));
  glBegin(GL_QUADS);
  for (int face = 0; face < 6; ++face) {
    const Eigen::Vector3d n =
        pose.linear() * Eigen::Vector3d(kNormals[face][0], kNormals[face][1], kNormals[face][2]);
    glNormal3d(n.x(), n.y(), n.z());
    for (int c : kFaces[face]) {
      const Eigen::Vector3d p = corner(c);
      glVertex3d(p.x(), p.y(), p.z());
    }
  }
  glEnd();
  glDisable(GL_LIGHTING);
  if (ghost) {
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glLineWidth(2);
  }
  Colour(edge);
  for (const auto& face : kFaces) {
    glBegin(GL_LINE_LOOP);
    for (int c : face) {
      const Eigen::Vector3d p = corner(c);
      glVertex3d(p.x(), p.y(), p.z());
    }
    glEnd();
  }
  glLineWidth(1);
}

}  // namespace

void Renderer::DrawScene(int frame) const {
  const Frame& f = recording_.frames[static_cast<size_t>(frame)];
  const double size = recording_.config.module_size_m;
  // Boxes: wood brown, dark edges; green once the task counts one placed.
  for (size_t b = 0; b < f.box_poses.size() && b < recording_.box_sizes.size(); ++b) {
    const bool placed = std::find(f.placed_boxes.begin(), f.placed_boxes.end(),
                                  static_cast<int>(b)) != f.placed_boxes.end();
    DrawBox(f.box_poses[b], recording_.box_sizes[b] / 2,
            placed ? Rgb{70, 180, 70} : Rgb{176, 122, 72},
            placed ? Rgb{20, 70, 20} : Rgb{60, 40, 20}, 1.0);
  }
  // Goal slots, once the task has begun: green ghost cubes.
  if (recording_.InMotion(frame)) {
    for (const sim::GoalSlot& slot : recording_.slots)
      DrawBox(slot.pose, slot.size / 2, Rgb{90, 200, 90}, Rgb{40, 150, 40}, 0.25);
  }
  if (!recording_.marker)
    return;
  // The marker: a red pole with a ring on the ground (TARGET's target, or
  // where PUSH's box was placed).
  const Eigen::Vector3d& m = *recording_.marker;
  const double ground = OnGround(m.x(), m.y(), 0.002);
  glDisable(GL_LIGHTING);
  glLineWidth(3);
  glColor3ub(210, 30, 40);
  glBegin(GL_LINES);
  glVertex3d(m.x(), m.y(), ground);
  glVertex3d(m.x(), m.y(), ground + 3 * size);
  glEnd();
  glBegin(GL_LINE_LOOP);
  for (int i = 0; i < 32; ++i) {
    const double a = 2 * std::numbers::pi * i / 32;
    glVertex3d(m.x() + 0.5 * size * std::cos(a), m.y() + 0.5 * size * std::sin(a), ground);
  }
  glEnd();
  glLineWidth(1);
}

void Renderer::DrawGround() const {
  const double size = recording_.config.module_size_m;
  const Eigen::Vector3d centre = recording_.frames.front().com;
  const int half_cells = 40;  // the grid spans 80 x 80 modules
  if (recording_.ground) {
    DrawTerrain();
    return;
  }
  const double x0 = std::round(centre.x() / size) * size, y0 = std::round(centre.y() / size) * size;
  const double extent = half_cells * size;
  glDisable(GL_LIGHTING);
  glColor3ub(222, 226, 214);
  glBegin(GL_QUADS);
  glVertex3d(x0 - extent, y0 - extent, 0);
  glVertex3d(x0 + extent, y0 - extent, 0);
  glVertex3d(x0 + extent, y0 + extent, 0);
  glVertex3d(x0 - extent, y0 + extent, 0);
  glEnd();
  // One line per module length, a darker one every 5.
  glBegin(GL_LINES);
  for (int i = -half_cells; i <= half_cells; ++i) {
    if (i % 5 == 0) {
      glColor3ub(150, 156, 140);
    } else {
      glColor3ub(196, 200, 188);
    }
    const double offset = i * size;
    glVertex3d(x0 + offset, y0 - extent, 0.0005);
    glVertex3d(x0 + offset, y0 + extent, 0.0005);
    glVertex3d(x0 - extent, y0 + offset, 0.0005);
    glVertex3d(x0 + extent, y0 + offset, 0.0005);
  }
  glEnd();
}

void Renderer::DrawPath(int frame) const {
  glDisable(GL_LIGHTING);
  // The start position: a green cross where the fitness is measured from.
  const Eigen::Vector3d& s = recording_.start_com;
  const double arm = 0.4 * recording_.config.module_size_m;
  glLineWidth(3);
  glColor3ub(20, 150, 60);
  glBegin(GL_LINES);
  glVertex3d(s.x() - arm, s.y(), OnGround(s.x() - arm, s.y(), 0.001));
  glVertex3d(s.x() + arm, s.y(), OnGround(s.x() + arm, s.y(), 0.001));
  glVertex3d(s.x(), s.y() - arm, OnGround(s.x(), s.y() - arm, 0.001));
  glVertex3d(s.x(), s.y() + arm, OnGround(s.x(), s.y() + arm, 0.001));
  glEnd();
  // The (x, y) path of the centre of mass so far.
  glColor3ub(200, 30, 40);
  glBegin(GL_LINE_STRIP);
  for (int i = 0; i <= frame; ++i) {
    const Eigen::Vector3d& c = recording_.frames[static_cast<size_t>(i)].com;
    glVertex3d(c.x(), c.y(), OnGround(c.x(), c.y(), 0.0015));
  }
  glEnd();
  glLineWidth(1);
}

void Renderer::DrawCreature(int frame) const {
  const Frame& f = recording_.frames[static_cast<size_t>(frame)];
  glEnable(GL_LIGHTING);
  glBegin(GL_TRIANGLES);
  for (const PartMesh& mesh : meshes_) {
    const Eigen::Isometry3d& pose = f.group_poses[static_cast<size_t>(mesh.group)];
    Colour(mesh.colour);
    for (const Triangle& t : mesh.triangles) {
      const Eigen::Vector3d n = pose.linear() * t.normal;
      glNormal3d(n.x(), n.y(), n.z());
      for (const Eigen::Vector3d& corner : t.corners) {
        const Eigen::Vector3d p = pose * corner;
        glVertex3d(p.x(), p.y(), p.z());
      }
    }
  }
  glEnd();
  // Dark edges between the faces make each half readable.
  glDisable(GL_LIGHTING);
  glColor3ub(40, 40, 40);
  for (const PartMesh& mesh : meshes_) {
    const Eigen::Isometry3d& pose = f.group_poses[static_cast<size_t>(mesh.group)];
    for (const std::vector<Eigen::Vector3d>& face : mesh.faces) {
      glBegin(GL_LINE_LOOP);
      for (const Eigen::Vector3d& corner : face) {
        const Eigen::Vector3d p = pose * corner;
        glVertex3d(p.x(), p.y(), p.z());
      }
      glEnd();
    }
  }
}

void Renderer::DrawWelds(int frame) const {
  const Frame& f = recording_.frames[static_cast<size_t>(frame)];
  if (f.welded_faces.empty())
    return;
  glDisable(GL_LIGHTING);
  Colour(replay::kWeldColour);
  // Just outside the face, so that the part's own face does not hide it.
  const double lift = 0.01 * recording_.config.module_size_m;
  for (const WeldFace& face : f.welded_faces) {
    const replay::FaceSquare square = replay::ConnectorSquare(
        recording_.layout, recording_.box_sizes, face, recording_.config.module_size_m);
    const Eigen::Isometry3d& pose = square.group >= 0
                                        ? f.group_poses[static_cast<size_t>(square.group)]
                                        : f.box_poses[static_cast<size_t>(square.box)];
    glBegin(GL_QUADS);
    for (const Eigen::Vector3d& corner : square.corners) {
      const Eigen::Vector3d p = pose * (corner + lift * square.normal);
      glVertex3d(p.x(), p.y(), p.z());
    }
    glEnd();
  }
}

void Renderer::DrawWeldTimeline(int frame, int width) const {
  const double motion_s = recording_.config.motion_s;
  if (!recording_.config.connectors.enabled || motion_s <= 0)
    return;
  const int left = 12, right = width - 12, y = 16;
  auto x_at = [&](double t_s) {
    return left +
           static_cast<int>(std::lround((right - left) * std::clamp(t_s / motion_s, 0.0, 1.0)));
  };
  glLineWidth(2);
  glColor3ub(120, 120, 120);
  glBegin(GL_LINES);
  glVertex2i(left, y);
  glVertex2i(right, y);
  for (const WeldRecord& w : recording_.result.welds) {
    if (w.trial != recording_.trial)
      continue;
    switch (w.cause) {
      case WeldRecord::Cause::kCapture:
        glColor3ub(40, 170, 60);
        break;
      case WeldRecord::Cause::kRelease:
        glColor3ub(40, 90, 220);
        break;
      default:
        glColor3ub(210, 40, 40);
        break;
    }
    glVertex2i(x_at(w.time_s), y - 7);
    glVertex2i(x_at(w.time_s), y + 7);
  }
  glEnd();
  if (recording_.InMotion(frame)) {
    const double t_s =
        recording_.Seconds(frame) - recording_.config.RestSteps() * recording_.config.time_step_s;
    glColor3ub(20, 20, 20);
    glBegin(GL_TRIANGLES);
    glVertex2i(x_at(t_s), y + 2);
    glVertex2i(x_at(t_s) - 6, y + 12);
    glVertex2i(x_at(t_s) + 6, y + 12);
    glEnd();
  }
  glLineWidth(1);
}

void Renderer::DrawOverlay(int frame, int width, int height, const std::string& status) const {
  glDisable(GL_LIGHTING);
  glDisable(GL_DEPTH_TEST);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  gluOrtho2D(0, width, 0, height);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  const double seconds = recording_.Seconds(frame);
  const std::string phi = recording_.InMotion(frame) ? fmt::format("{:+.3f} module lengths",
                                                                   recording_.FitnessSoFar(frame))
                                                     : std::string("-");
  const std::vector<std::string> lines = {
      fmt::format("{}   t = {:5.2f} s   {}", recording_.config.task.kind(), seconds,
                  recording_.InMotion(frame) ? "motion" : "rest"),
      fmt::format("fitness so far: {}", phi),
      recording_.frames[static_cast<size_t>(frame)].stage.empty()
          ? std::string()
          : "stage: " + recording_.frames[static_cast<size_t>(frame)].stage,
      status,
  };
  glColor3ub(20, 20, 20);
  int y = height - 24;
  for (const std::string& line : lines) {
    if (line.empty())
      continue;
    glRasterPos2i(12, y);
    glutBitmapString(GLUT_BITMAP_HELVETICA_18,
                     reinterpret_cast<const unsigned char*>(line.c_str()));
    y -= 24;
  }
  DrawWeldTimeline(frame, width);
  glEnable(GL_DEPTH_TEST);
}

void Renderer::Draw(int frame, const OrbitCamera& camera, int width, int height,
                    const std::string& status) const {
  frame = std::clamp(frame, 0, static_cast<int>(recording_.frames.size()) - 1);
  glViewport(0, 0, width, height);
  glClearColor(0.86f, 0.91f, 0.97f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  gluPerspective(40.0, static_cast<double>(width) / std::max(1, height), 0.01, 200.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  const Eigen::Vector3d eye = camera.Eye();
  gluLookAt(eye.x(), eye.y(), eye.z(), camera.target.x(), camera.target.y(), camera.target.z(), 0,
            0, 1);
  const GLfloat light[] = {0.4f, -0.5f, 1.0f, 0.0f};  // directional, from above
  const GLfloat ambient[] = {0.35f, 0.35f, 0.35f, 1.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, light);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  // The scene below is drawn in the simulation's coordinates; the matrix
  // turns it upright, after the light, which stays above in the upright frame.
  glMultMatrixd(upright_.matrix().data());
  glEnable(GL_LIGHT0);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_FLAT);
  DrawGround();
  DrawPath(frame);
  DrawScene(frame);
  DrawCreature(frame);
  DrawWelds(frame);
  DrawOverlay(frame, width, height, status);
}

}  // namespace molecube::view
