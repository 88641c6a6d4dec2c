// Draws one frame of a replay with legacy OpenGL (the context comes from
// freeglut, on a screen or under Xvfb): the ground with a grid in module
// units (or the task's terrain), the start position, the path of the centre
// of mass so far, the task's boxes and marker, every part in the colour of
// its kind, the welded faces (with connectors), and an overlay with the
// task, the time, the phase, the current fitness, the task's stage and the
// welds' events in time. Everything is drawn in the upright frame
// (worker/sim/replay/upright_frame.h): on a tilted ground the floor is a slope.
#pragma once

#include <string>
#include <vector>

#include "viewer/camera.h"
#include "worker/sim/replay/recording.h"
#include "worker/sim/replay/scene.h"

namespace molecube::view {

using replay::Frame;
using replay::PartMesh;
using replay::Recording;
using replay::Rgb;
using replay::TerrainSamples;
using replay::Triangle;

class Renderer {
 public:
  explicit Renderer(const Recording& recording);

  // Into the current GL context's back buffer, `width` x `height` pixels.
  // `status` is an extra overlay line (paused, speed); may be empty.
  void Draw(int frame, const OrbitCamera& camera, int width, int height,
            const std::string& status) const;
  // A camera that frames the whole path and the body.
  OrbitCamera FramingCamera() const;
  // Where a camera that follows the creature looks at `frame`: a module
  // above its centre of mass's ground point, in the drawing (upright) frame.
  Eigen::Vector3d FollowTarget(int frame) const;

 private:
  void DrawGround() const;
  // A task's terrain, shaded by height, with the grid lines following it.
  void DrawTerrain() const;
  // The task's boxes and marker.
  void DrawScene(int frame) const;
  // Just above the ground at (x, y), for lines drawn on it.
  double OnGround(double x, double y, double above) const;
  void DrawPath(int frame) const;
  void DrawCreature(int frame) const;
  // With connectors: every welded face, in the weld colour.
  void DrawWelds(int frame) const;
  void DrawOverlay(int frame, int width, int height, const std::string& status) const;
  // With connectors: the motion phase as a bar along the bottom, a tick at
  // each capture (green), release (blue) and break (red) of the replayed
  // trial, and a cursor at the frame's time.
  void DrawWeldTimeline(int frame, int width) const;

  const Recording& recording_;
  Eigen::Isometry3d upright_;  // the simulation's world -> the drawing frame
  std::vector<PartMesh> meshes_;
  TerrainSamples terrain_;  // the task's terrain; empty on flat ground
};

}  // namespace molecube::view
