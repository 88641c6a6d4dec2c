// A creature as other simulators describe robots: links and revolute
// joints, with the masses, inertias and shapes the simulator builds
// (docs/export.md). The engine-neutral half of export: the URDF, MJCF and
// SDF writers (export_formats.h) only spell this out. A plain value.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/genome.h"
#include "common/sim_config.h"
#include "worker/sim/creature_layout.h"

namespace molecube::sim {

// One convex part shape, shared by the parts that have it: a molecube half
// of one orientation, in module-local coordinates (the cube
// [-s/2, s/2]^3 at assembly), as triangles wound counter-clockwise seen
// from outside.
struct ExportMesh {
  std::string name;  // a file stem: "half_o3_plus"
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;
};

// A part's shape in its link: a mesh (a molecube half) or a box (a passive
// cube), drawn and collided alike.
struct ExportGeometry {
  std::string name;                                        // "m4_plus", "m2_cube"
  int mesh = -1;                                           // into ExportModel::meshes; -1: a box
  double box_edge = 0;                                     // a box's edge (m)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // part frame (module centre) -> link
  std::array<double, 4> rgba{};
};

// One rigid group. Its frame has the world's axes at assembly, with the
// origin at the joint that links it to its parent (the root's: module 0's
// centre), so every joint's origin is a translation.
struct ExportLink {
  std::string name;  // "base" for the root, else "link_<group>"
  int group = 0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();   // world, at assembly (m)
  double mass = 0;                                    // kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // link frame (m)
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the com, link axes (kg m^2)
  std::vector<ExportGeometry> geometries;
  int parent_joint = -1;  // into ExportModel::joints; -1 for the root
};

// One molecube's motor: a revolute joint without limits whose angle is the
// simulator's JointAngle, which turns positive as the "-" half turns about
// the layout's axis (from the "-" half towards the "+" half) relative to
// the "+" half. So the joint's axis is the layout's when the child link
// holds the "-" half, and the opposite when it holds the "+" half.
struct ExportJoint {
  std::string name;  // "m<module>"
  int module = 0;
  int parent_link = 0, child_link = 0;               // into ExportModel::links
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // the child's origin in the parent's frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   // unit, in both links' frames
  bool child_holds_plus = true;
};

struct ExportModel {
  std::string name;
  std::vector<ExportLink> links;  // parents before children; links[0] is the root
  std::vector<ExportJoint> joints;
  std::vector<ExportMesh> meshes;
  // Pairs of links (into links) that must not collide: they hold modules
  // that are directly joined (docs/model.md), as the simulator filters
  // module pairs; a format that filters by link filters these whole.
  std::vector<std::pair<int, int>> excluded_pairs;
  // Pairs of geometries (their names) that collide with each other: the
  // parts of different links whose modules are not directly joined, as the
  // simulator pairs them (none when self_collision is off).
  std::vector<std::pair<std::string, std::string>> colliding_parts;
  double friction = 0, restitution = 0;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  // m/s^2, the ground's frame (z up)
  double clearance_m = 0;           // the lowest face's height above the ground, as assembled
  double stall_torque_nm = 0;       // each motor's effort limit
  double velocity_limit_rad_s = 0;  // each motor's speed limit
  // What the formats cannot hold, for the sidecar JSON.
  Genome genome;
  SimConfig config;
};

// The creature as the simulator builds its nominal trial (trial 0, unlifted
// by any perturbation), in its assembled pose: every joint at angle 0, the
// lowest face a hair above the ground, as at the start of the rest phase.
// Throws InputError when the genome or config cannot be simulated, or when
// the trial's scene holds several creatures (a task of copies or partners:
// their robot forms by welds during the motion).
ExportModel BuildExportModel(const Genome& genome, const SimConfig& config,
                             const std::string& name);
// The same from a layout of one creature (no genome: the sidecar's is
// empty), as a representation that builds its world from the model does
// (worker/sim/mujoco/). Precondition: layout.creatures.size() == 1.
ExportModel ModelOfLayout(const CreatureLayout& layout, const SimConfig& config,
                          const std::string& name);

}  // namespace molecube::sim
