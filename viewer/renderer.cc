#include "viewer/renderer.h"

#include <algorithm>
#include <cmath>

#include <GL/freeglut.h>
#include <fmt/format.h>

namespace molecube::view {

namespace {

void Colour(const Rgb& c) {
  glColor3ub(c[0], c[1], c[2]);
}

}  // namespace

Renderer::Renderer(const Recording& recording)
    : recording_(recording),
      meshes_(BuildMeshes(recording.layout, recording.config.module_size_m)) {}

OrbitCamera Renderer::FramingCamera() const {
  Eigen::Vector3d low = recording_.frames.front().com, high = low;
  for (const Frame& f : recording_.frames) {
    low = low.cwiseMin(f.com);
    high = high.cwiseMax(f.com);
  }
  // The body's reach around its centre of mass, from its assembly layout.
  double reach = recording_.config.module_size_m;
  for (const sim::Part& p : recording_.layout.parts) {
    reach = std::max(reach, (p.module_centre - recording_.frames.front().com).norm() +
                                recording_.config.module_size_m);
  }
  OrbitCamera camera;
  camera.target = (low + high) / 2;
  camera.target.z() = recording_.config.module_size_m;
  const double span = (high - low).head<2>().norm() + 2 * reach;
  camera.distance_m = std::max(0.5, 0.95 * span);
  return camera;
}

void Renderer::DrawGround() const {
  const double size = recording_.config.module_size_m;
  const Eigen::Vector3d centre = recording_.frames.front().com;
  const int half_cells = 40;  // the grid spans 80 x 80 modules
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
  glVertex3d(s.x() - arm, s.y(), 0.001);
  glVertex3d(s.x() + arm, s.y(), 0.001);
  glVertex3d(s.x(), s.y() - arm, 0.001);
  glVertex3d(s.x(), s.y() + arm, 0.001);
  glEnd();
  // The (x, y) path of the centre of mass so far.
  glColor3ub(200, 30, 40);
  glBegin(GL_LINE_STRIP);
  for (int i = 0; i <= frame; ++i) {
    const Eigen::Vector3d& c = recording_.frames[static_cast<size_t>(i)].com;
    glVertex3d(c.x(), c.y(), 0.0015);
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
      fmt::format("t = {:5.2f} s   {}", seconds, recording_.InMotion(frame) ? "motion" : "rest"),
      fmt::format("fitness so far: {}", phi),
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
  glEnable(GL_LIGHT0);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_FLAT);
  DrawGround();
  DrawPath(frame);
  DrawCreature(frame);
  DrawOverlay(frame, width, height, status);
}

}  // namespace molecube::view
