// The export (worker/sim/export/): each format's file, read back by that
// format's own parser (urdfdom, libsdformat, MuJoCo), holds the simulator's
// masses and inertias, and its links sit where the Bullet world's groups do,
// both as assembled and, driven by the world's joint angles, a second into the
// motion. The meshes are the parts' closed hulls.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <sdf/sdf.hh>
#include <unistd.h>
#include <urdf_parser/urdf_parser.h>

#include "common/genome_file.h"
#include "common/input_error.h"
#include "common/random_creature.h"
#include "common/rng.h"
#include "worker/sim/episode.h"
#include "worker/sim/export/export_formats.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/simulator.h"

namespace molecube::sim {
namespace {

// What a file says of its links and joints, in its own frames.
struct FileLink {
  double mass = 0;
  Eigen::Vector3d com;                                          // link frame
  Eigen::Matrix3d inertia;                                      // about the com, link axes
  Eigen::Isometry3d assembled = Eigen::Isometry3d::Identity();  // link frame -> world
};
struct FileJoint {
  std::string parent, child;
  Eigen::Vector3d axis;  // unit, in the child's frame
  double effort = 0, velocity = 0;
};
struct FileModel {
  std::map<std::string, FileLink> links;
  std::map<std::string, FileJoint> joints;
};

Eigen::Matrix3d Symmetric(double xx, double xy, double xz, double yy, double yz, double zz) {
  Eigen::Matrix3d m;
  m << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return m;
}

// base_origin: where the root link's frame is (URDF has no base pose: the
// sidecar gives it).
FileModel ReadUrdf(const std::string& path, const Eigen::Vector3d& base_origin) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(path);
  EXPECT_TRUE(urdf) << path;
  FileModel model;
  if (!urdf)
    return model;
  std::map<std::string, Eigen::Isometry3d> parent_to_child;
  for (const auto& [name, joint] : urdf->joints_) {
    EXPECT_EQ(joint->type, urdf::Joint::CONTINUOUS) << name;
    const urdf::Pose& o = joint->parent_to_joint_origin_transform;
    double x, y, z, w;
    o.rotation.getQuaternion(x, y, z, w);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::Quaterniond(w, x, y, z).toRotationMatrix();
    t.translation() = Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
    parent_to_child[joint->child_link_name] = t;
    model.joints[name] = {joint->parent_link_name, joint->child_link_name,
                          Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z),
                          joint->limits->effort, joint->limits->velocity};
  }
  // The links' assembled frames from the root down.
  std::function<void(const urdf::LinkConstSharedPtr&, const Eigen::Isometry3d&)> walk =
      [&](const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& frame) {
        FileLink& out = model.links[link->name];
        out.assembled = frame;
        const urdf::Inertial& i = *link->inertial;
        EXPECT_EQ(i.origin.rotation.w, 1.0) << link->name;  // the tensor in the link's axes
        out.mass = i.mass;
        out.com = Eigen::Vector3d(i.origin.position.x, i.origin.position.y, i.origin.position.z);
        out.inertia = Symmetric(i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz);
        for (const urdf::LinkSharedPtr& child : link->child_links)
          walk(child, frame * parent_to_child.at(child->name));
      };
  walk(urdf->getRoot(), Eigen::Isometry3d(Eigen::Translation3d(base_origin)));
  return model;
}

Eigen::Isometry3d FromPose(const ignition::math::Pose3d& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() =
      Eigen::Quaterniond(p.Rot().W(), p.Rot().X(), p.Rot().Y(), p.Rot().Z()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.Pos().X(), p.Pos().Y(), p.Pos().Z());
  return t;
}

FileModel ReadSdf(const std::string& path, const std::string& name) {
  FileModel model;
  sdf::Root root;
  const sdf::Errors errors = root.Load(path);
  for (const sdf::Error& e : errors)
    ADD_FAILURE() << path << ": " << e.Message();
  if (!errors.empty() || root.WorldCount() != 1)
    return model;
  const sdf::Model* creature = root.WorldByIndex(0)->ModelByName(name);
  EXPECT_NE(creature, nullptr);
  if (creature == nullptr)
    return model;
  for (uint64_t l = 0; l < creature->LinkCount(); ++l) {
    const sdf::Link* link = creature->LinkByIndex(l);
    ignition::math::Pose3d pose;
    EXPECT_TRUE(link->SemanticPose().Resolve(pose, "__model__").empty());
    FileLink& out = model.links[link->Name()];
    out.assembled = FromPose(pose);
    const ignition::math::Inertiald& inertial = link->Inertial();
    out.mass = inertial.MassMatrix().Mass();
    const Eigen::Isometry3d com = FromPose(inertial.Pose());
    out.com = com.translation();
    const ignition::math::Matrix3d moi = inertial.MassMatrix().Moi();
    Eigen::Matrix3d local;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        local(r, c) = moi(r, c);
    out.inertia = com.linear() * local * com.linear().transpose();
  }
  for (uint64_t j = 0; j < creature->JointCount(); ++j) {
    const sdf::Joint* joint = creature->JointByIndex(j);
    EXPECT_EQ(joint->Type(), sdf::JointType::REVOLUTE) << joint->Name();
    const sdf::JointAxis* axis = joint->Axis(0);
    ignition::math::Vector3d xyz;
    EXPECT_TRUE(axis->ResolveXyz(xyz, joint->ChildLinkName()).empty());
    model.joints[joint->Name()] = {joint->ParentLinkName(), joint->ChildLinkName(),
                                   Eigen::Vector3d(xyz.X(), xyz.Y(), xyz.Z()), axis->Effort(),
                                   axis->MaxVelocity()};
  }
  return model;
}

// The layout's group of a link, by the exporter's names.
int GroupOfLink(const std::string& name) {
  return name == "base" ? 0 : std::stoi(name.substr(std::string("link_").size()));
}

int JointOfModule(const CreatureLayout& layout, int module) {
  for (size_t j = 0; j < layout.joints.size(); ++j) {
    if (layout.joints[j].module == module)
      return static_cast<int>(j);
  }
  ADD_FAILURE() << "no joint for module " << module;
  return 0;
}

// The trial's world a second into its motion phase, where the joints have
// turned well away from their assembled angles (the rest phase holds them
// near 0, which would not tell a joint's sign).
struct Settled {
  std::vector<Eigen::Isometry3d> group_pose;  // assembly-time world -> now, by group
  std::vector<double> angle;                  // by layout joint
};
Settled SettleAndRead(const Genome& genome, const SimConfig& config) {
  Episode episode(genome, config, 0);
  const int steps =
      std::min(episode.rest_steps() + config.StepsPerTick() * 60, episode.total_steps());
  while (episode.steps() < steps && episode.Step()) {
  }
  Settled settled;
  for (int g = 0; g < episode.layout().group_count; ++g)
    settled.group_pose.push_back(episode.world().Group(g).pose);
  for (size_t j = 0; j < episode.layout().joints.size(); ++j)
    settled.angle.push_back(episode.world().JointAngle(static_cast<int>(j)));
  return settled;
}

void ExpectNear(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tolerance,
                const std::string& what) {
  EXPECT_LT((a.translation() - b.translation()).norm(), tolerance) << what;
  EXPECT_LT((a.linear() - b.linear()).norm(), tolerance) << what;
}

// A file's links against the simulator: masses, inertias and assembled
// frames against its bodies and layout, the joints against its hinges,
// and the links driven by the settled world's angles against its groups.
void CheckAgainstSimulator(const FileModel& file, const CreatureLayout& layout,
                           const CreatureBodies& bodies, const SimConfig& config,
                           const Settled& settled, const std::string& what) {
  ASSERT_EQ(file.links.size(), static_cast<size_t>(layout.group_count)) << what;
  ASSERT_EQ(file.joints.size(), layout.joints.size()) << what;
  for (const auto& [name, link] : file.links) {
    const int g = GroupOfLink(name);
    const GroupBody& body = bodies.groups[static_cast<size_t>(g)];
    const std::string where = what + " link " + name;
    EXPECT_NEAR(link.mass, body.mass, 1e-12 * body.mass) << where;
    EXPECT_LT((link.assembled * link.com - body.frame.translation()).norm(), 1e-12) << where;
    const Eigen::Matrix3d world_inertia =
        link.assembled.linear() * link.inertia * link.assembled.linear().transpose();
    const Eigen::Matrix3d sim_inertia =
        body.frame.linear() * body.principal_inertia.asDiagonal() * body.frame.linear().transpose();
    EXPECT_LT((world_inertia - sim_inertia).norm(), 1e-9 * sim_inertia.norm()) << where;
    const int j = layout.group_parent_joint[static_cast<size_t>(g)];
    const Eigen::Vector3d origin =
        j < 0 ? layout.parts.front().module_centre : layout.joints[static_cast<size_t>(j)].anchor;
    EXPECT_LT((link.assembled.translation() - origin).norm(), 1e-12) << where;
  }
  std::map<std::string, Eigen::Isometry3d> now;
  now["base"] = settled.group_pose[0] * file.links.at("base").assembled;
  // Parents before children: the layout's group order.
  for (const int g : layout.group_order) {
    const int j = layout.group_parent_joint[static_cast<size_t>(g)];
    if (j < 0)
      continue;
    const Joint& hinge = layout.joints[static_cast<size_t>(j)];
    const std::string name = fmt::format("m{}", hinge.module);
    ASSERT_TRUE(file.joints.count(name)) << what << " " << name;
    const FileJoint& joint = file.joints.at(name);
    const FileLink& parent = file.links.at(joint.parent);
    const FileLink& child = file.links.at(joint.child);
    EXPECT_EQ(GroupOfLink(joint.child), g) << what << " " << name;
    EXPECT_EQ(GroupOfLink(joint.parent), layout.group_parent[static_cast<size_t>(g)]) << name;
    // The file's angle is the simulator's, which turns positive as the "-"
    // half turns about the layout's axis relative to the "+" half.
    const double sign = hinge.minus_group == g ? 1.0 : -1.0;
    EXPECT_LT((child.assembled.linear() * joint.axis - sign * hinge.axis).norm(), 1e-12) << name;
    EXPECT_DOUBLE_EQ(joint.effort, config.motor_max_torque_nm) << name;
    EXPECT_DOUBLE_EQ(joint.velocity, config.motor.no_load_speed_rad_s) << name;
    const double q = settled.angle[static_cast<size_t>(JointOfModule(layout, hinge.module))];
    now[joint.child] = now.at(joint.parent) * (parent.assembled.inverse() * child.assembled) *
                       Eigen::AngleAxisd(q, joint.axis.normalized());
  }
  for (const auto& [name, pose] : now) {
    const Eigen::Isometry3d expected =
        settled.group_pose[static_cast<size_t>(GroupOfLink(name))] * file.links.at(name).assembled;
    ExpectNear(pose, expected, 1e-5, what + " link " + name + " in the motion");
  }
}

// MuJoCo's model of the MJCF: its bodies' masses and inertias, and with
// the free joint and the hinges set from the settled world, mj_kinematics'
// body frames against the groups'.
void CheckMujoco(const std::string& path, const CreatureLayout& layout,
                 const CreatureBodies& bodies, const Settled& settled, bool self_collision,
                 const std::string& what) {
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  ASSERT_NE(m, nullptr) << what << ": " << error;
  EXPECT_EQ(m->nbody, layout.group_count + 1) << what;  // and the world body
  EXPECT_EQ(m->nu, static_cast<int>(layout.joints.size())) << what;
  // The parts collide in the simulator's pairs: those of different groups
  // whose modules are not directly joined, each once, and nothing else by
  // MuJoCo's own filter (contype and conaffinity 0).
  std::set<std::pair<std::string, std::string>> expected_pairs, pairs;
  const auto ordered = [](std::string a, std::string b) {
    return a < b ? std::pair(std::move(a), std::move(b)) : std::pair(std::move(b), std::move(a));
  };
  const auto part_name = [&](const Part& part) {
    return fmt::format("m{}_{}", part.module,
                       part.kind == PartKind::kPassiveCube ? "cube"
                       : part.kind == PartKind::kPlusHalf  ? "plus"
                                                           : "minus");
  };
  for (size_t a = 0; a < layout.parts.size() && self_collision; ++a) {
    for (size_t b = a + 1; b < layout.parts.size(); ++b) {
      const Part& pa = layout.parts[a];
      const Part& pb = layout.parts[b];
      if (pa.group != pb.group &&
          !layout.joined[static_cast<size_t>(pa.module)][static_cast<size_t>(pb.module)])
        expected_pairs.insert(ordered(part_name(pa), part_name(pb)));
    }
  }
  for (int i = 0; i < m->npair; ++i) {
    const auto pair = ordered(mj_id2name(m, mjOBJ_GEOM, m->pair_geom1[i]),
                              mj_id2name(m, mjOBJ_GEOM, m->pair_geom2[i]));
    EXPECT_TRUE(pairs.insert(pair).second)
        << what << ": pair " << pair.first << " " << pair.second << " twice";
  }
  EXPECT_EQ(pairs, expected_pairs) << what;
  // The ground meets the parts only at their ground points: a sphere at
  // each vertex of each part's hull (10 for a half, 8 for a cube).
  int ground_points = 0, expected_points = 0;
  for (const Part& part : layout.parts) {
    const int g = mj_name2id(m, mjOBJ_GEOM, part_name(part).c_str());
    ASSERT_GE(g, 0) << what << " " << part_name(part);
    EXPECT_EQ(m->geom_contype[g] | m->geom_conaffinity[g], 0) << what << " " << part_name(part);
    expected_points += part.kind == PartKind::kPassiveCube ? 8 : 10;
  }
  const int ground = mj_name2id(m, mjOBJ_GEOM, "ground");
  for (int g = 0; g < m->ngeom; ++g) {
    if (g != ground && (m->geom_contype[g] & m->geom_conaffinity[ground]) != 0) {
      EXPECT_EQ(m->geom_type[g], mjGEOM_SPHERE) << what;
      ++ground_points;
    }
  }
  EXPECT_EQ(ground_points, expected_points) << what;
  mjData* d = mj_makeData(m);
  for (int b = 1; b < m->nbody; ++b) {
    const std::string name = mj_id2name(m, mjOBJ_BODY, b);
    const int g = GroupOfLink(name);
    const GroupBody& body = bodies.groups[static_cast<size_t>(g)];
    EXPECT_NEAR(m->body_mass[b], body.mass, 1e-12) << what << " " << name;
    const mjtNum* iq = m->body_iquat + ptrdiff_t{4} * b;
    const Eigen::Matrix3d axes = Eigen::Quaterniond(iq[0], iq[1], iq[2], iq[3]).toRotationMatrix();
    const Eigen::Matrix3d inertia =
        axes * Eigen::Map<const Eigen::Vector3d>(m->body_inertia + ptrdiff_t{3} * b).asDiagonal() *
        axes.transpose();
    const Eigen::Matrix3d sim_inertia =
        body.frame.linear() * body.principal_inertia.asDiagonal() * body.frame.linear().transpose();
    // MuJoCo's compiler diagonalises the tensor to its own tolerance.
    EXPECT_LT((inertia - sim_inertia).norm(), 1e-6 * sim_inertia.norm()) << what << " " << name;
  }
  // The root: the group's pose moves the link frame, which has the world's
  // axes at assembly, so its rotation is the body's quaternion.
  const int root = mj_name2id(m, mjOBJ_BODY, "base");
  const Eigen::Isometry3d root_now =
      settled.group_pose[0] * Eigen::Translation3d(layout.parts.front().module_centre);
  const Eigen::Quaterniond root_rotation(root_now.linear());
  const int free = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "root")];
  for (int k = 0; k < 3; ++k)
    d->qpos[free + k] = root_now.translation()[k];
  d->qpos[free + 3] = root_rotation.w();
  d->qpos[free + 4] = root_rotation.x();
  d->qpos[free + 5] = root_rotation.y();
  d->qpos[free + 6] = root_rotation.z();
  for (size_t j = 0; j < layout.joints.size(); ++j) {
    const std::string name = fmt::format("m{}", layout.joints[j].module);
    const int id = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    ASSERT_GE(id, 0) << what << " " << name;
    d->qpos[m->jnt_qposadr[id]] = settled.angle[j];
  }
  mj_kinematics(m, d);
  for (int b = 1; b < m->nbody; ++b) {
    const std::string name = mj_id2name(m, mjOBJ_BODY, b);
    const int g = GroupOfLink(name);
    const int j = layout.group_parent_joint[static_cast<size_t>(g)];
    const Eigen::Vector3d origin =
        j < 0 ? layout.parts.front().module_centre : layout.joints[static_cast<size_t>(j)].anchor;
    const Eigen::Isometry3d expected =
        settled.group_pose[static_cast<size_t>(g)] * Eigen::Translation3d(origin);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Map<const Eigen::Vector3d>(d->xpos + ptrdiff_t{3} * b);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        pose.linear()(r, c) = d->xmat[9 * b + 3 * r + c];
    ExpectNear(pose, expected, 1e-5, what + " body " + name + " in the motion");
  }
  (void)root;
  mj_deleteData(d);
  mj_deleteModel(m);
}

// A binary STL's triangles.
std::vector<std::array<Eigen::Vector3d, 3>> ReadStl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;
  EXPECT_GE(bytes.size(), 84u) << path;
  if (bytes.size() < 84)
    return triangles;
  uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  EXPECT_EQ(bytes.size(), 84u + 50u * count) << path;
  for (uint32_t t = 0; t < count && 84 + 50 * (t + 1) <= bytes.size(); ++t) {
    float f[12];
    std::memcpy(f, bytes.data() + 84 + size_t{50} * t, sizeof f);
    triangles.push_back({Eigen::Vector3d(f[3], f[4], f[5]), Eigen::Vector3d(f[6], f[7], f[8]),
                         Eigen::Vector3d(f[9], f[10], f[11])});
  }
  return triangles;
}

class ExportTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("molecube_export_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Every format of the creature, read back and checked.
  void CheckCreature(const Genome& genome, const SimConfig& config, const std::string& what) {
    const ExportModel model = BuildExportModel(genome, config, "creature");
    const PreparedCreature prepared = Prepare(genome, config, 0);
    const CreatureBodies bodies = BuildCreatureBodies(prepared.layout, config);
    const Settled settled = SettleAndRead(genome, config);
    const std::string urdf = (dir_ / "creature.urdf").string();
    const std::string mjcf = (dir_ / "creature.xml").string();
    const std::string sdf = (dir_ / "creature.sdf").string();
    const ExportedFiles files = WriteExport(model, ExportFormat::kUrdf, urdf);
    WriteExport(model, ExportFormat::kMjcf, mjcf);
    WriteExport(model, ExportFormat::kSdf, sdf);

    const nlohmann::json sidecar = nlohmann::json::parse(std::ifstream(files.sidecar));
    const std::vector<double> base = sidecar["links"][0]["origin_m"];
    // Debian's own URDF checker (liburdfdom-tools). One thread runs it.
    const std::string check = "check_urdf '" + urdf + "' > /dev/null";
    EXPECT_EQ(std::system(check.c_str()), 0) << what;  // NOLINT(concurrency-mt-unsafe)
    CheckAgainstSimulator(ReadUrdf(urdf, Eigen::Vector3d(base[0], base[1], base[2])),
                          prepared.layout, bodies, config, settled, what + " (URDF)");
    CheckAgainstSimulator(ReadSdf(sdf, "creature"), prepared.layout, bodies, config, settled,
                          what + " (SDF)");
    CheckMujoco(mjcf, prepared.layout, bodies, settled, config.self_collision, what + " (MJCF)");

    // Each mesh is a half's closed hull, wound outwards: its volume is half
    // the cube's (the divergence theorem over its triangles).
    for (const std::string& mesh : files.meshes) {
      double volume = 0;
      for (const auto& t : ReadStl(mesh))
        volume += t[0].dot(t[1].cross(t[2])) / 6;
      const double s = config.module_size_m;
      EXPECT_NEAR(volume, s * s * s / 2, 1e-6 * s * s * s) << mesh;
    }
    EXPECT_EQ(sidecar["controller"]["kind"], config.controller.kind()) << what;
    EXPECT_EQ(sidecar["controller"]["rate_hz"], config.control.rate_hz) << what;
    EXPECT_EQ(ParseGenomeJson(sidecar["genome"].dump(), "sidecar", config.max_modules), genome)
        << what;
    EXPECT_EQ(sidecar["joints"].size(), prepared.layout.joints.size()) << what;
  }

  std::filesystem::path dir_;
};

TEST_F(ExportTest, EveryExampleReadsBackAsTheSimulatorBuildsIt) {
  for (const std::string name : {"walker", "single", "limits", "passive_block"}) {
    const std::string path = std::string(MOLECUBE_SOURCE_DIR) + "/examples/" + name + ".pbtxt";
    const CreatureFile file = LoadCreatureFile(path, 64);
    const SimConfig config = file.sim_config.value_or(SimConfig{});
    CheckCreature(file.genome, config, name);
  }
}

TEST_F(ExportTest, TheMotionTurnsTheJointsFarEnoughToTellTheirSigns) {
  // The poses checked in CheckCreature are a second into the motion.
  const CreatureFile file =
      LoadCreatureFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/walker.pbtxt", 64);
  const Settled settled = SettleAndRead(file.genome, file.sim_config.value_or(SimConfig{}));
  double largest = 0;
  for (const double q : settled.angle)
    largest = std::max(largest, std::abs(q));
  EXPECT_GT(largest, 0.2);
}

TEST_F(ExportTest, RandomCreaturesReadBackAsTheSimulatorBuildsThem) {
  SimConfig config;
  config.rest_s = 2;  // enough to settle into a pose that is not the assembled one
  RandomCreatureOptions options;
  options.limits = config.Limits();
  options.controller = config.controller;
  Rng rng(36);
  for (int i = 0; i < 12; ++i) {
    const int modules = 2 + static_cast<int>(rng.UniformInt(0, 20));
    CheckCreature(RandomCreature(modules, options, rng), config,
                  fmt::format("random creature {} of {} modules", i, modules));
  }
}

TEST_F(ExportTest, AUrdfOfACreatureWithConnectorsIsRefusedWithTheReason) {
  const CreatureFile file =
      LoadCreatureFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/builder.pbtxt", 64);
  ASSERT_TRUE(file.sim_config && file.sim_config->connectors.enabled);
  const ExportModel model = BuildExportModel(file.genome, *file.sim_config, "builder");
  const std::string urdf = (dir_ / "builder.urdf").string();
  try {
    WriteExport(model, ExportFormat::kUrdf, urdf);
    FAIL() << "exported";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("URDF cannot hold a loop"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(urdf));
  // The tree itself exports where the format can say what it leaves out.
  const ExportedFiles files = WriteExport(model, ExportFormat::kMjcf, (dir_ / "b.xml").string());
  const nlohmann::json sidecar = nlohmann::json::parse(std::ifstream(files.sidecar));
  EXPECT_NE(sidecar["connectors"].get<std::string>().find("not in the file"), std::string::npos);
}

TEST_F(ExportTest, AGenomeTheSimulatorRefusesIsRefusedWithItsReason) {
  SimConfig config;
  config.max_modules = 2;
  const CreatureFile file =
      LoadCreatureFile(std::string(MOLECUBE_SOURCE_DIR) + "/examples/walker.pbtxt", 64);
  try {
    BuildExportModel(file.genome, config, "walker");
    FAIL() << "exported";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot export the creature"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace molecube::sim
