#include "worker/sim/tasks/build_task.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common/portable_math.h"
#include "worker/sim/slot_assignment.h"
#include "worker/sim/stage_track.h"
#include "worker/sim/tasks/locomotion_task.h"
#include "worker/sim/tasks/push_task.h"
#include "worker/sim/tasks/target_task.h"

namespace molecube::sim {
namespace {

// The cube's 24 proper symmetries: the signed permutation matrices of
// determinant +1.
std::vector<Eigen::Matrix3d> CubeSymmetries() {
  std::vector<Eigen::Matrix3d> symmetries;
  const std::array<std::array<int, 3>, 6> permutations = {
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (const auto& p : permutations) {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
      for (int row = 0; row < 3; ++row)
        m(row, p[static_cast<size_t>(row)]) = (signs >> row & 1) != 0 ? -1.0 : 1.0;
      if (m.determinant() > 0)
        symmetries.push_back(m);
    }
  }
  return symmetries;
}

class BuildTask final : public Task {
 public:
  explicit BuildTask(const SimConfig& config)
      : config_(config), spec_(config.task.Get<BuildSpec>()), track_(BuildStages(spec_)) {}

  void Begin(const CreatureLayout& layout, CreatureWorld& world) override {
    const double s = config_.module_size_m;
    const Eigen::Vector3d front = CreatureFront(layout, world, s);
    const BuildScene scene = MakeBuildScene(spec_);
    size_ = Eigen::Vector3d::Constant(spec_.block_size_modules * s);
    for (const BlockPose& pose : scene.blocks) {
      BoxBody box;
      box.size = size_;
      box.mass_kg = spec_.block_mass_kg;
      box.friction = spec_.block_friction;
      box.pose = BlockWorldPose(front, pose, spec_, s);
      Block block;
      block.box = world.AddBox(box);
      blocks_.push_back(block);
    }
    for (const BlockPose& pose : scene.slots) {
      Slot slot;
      slot.pose = BlockWorldPose(front, pose, spec_, s);
      slots_.push_back(slot);
    }
    start_ = CentreOfMass(layout, world);
    StartStage(layout, world);
  }

  std::string Observe(const CreatureLayout& layout, const CreatureWorld& world) override {
    const std::vector<WeldEvent>& events = world.WeldEvents();
    for (; events_seen_ < events.size(); ++events_seen_) {
      const WeldEvent& e = events[events_seen_];
      Block* block = e.other.block >= 0 ? OfBox(e.other.block) : nullptr;
      if (block == nullptr)
        continue;
      if (e.cause == WeldCause::kCapture)
        ++welds_formed_;
      else  // released or broken in the step just taken: where it is now
        block->let_go_at = world.Box(block->box).com;
    }
    for (size_t b = 0; b < blocks_.size(); ++b) {
      if (std::string error =
              BoxError(world.Box(blocks_[b].box), config_, fmt::format("block {}", b));
          !error.empty())
        return error;
    }
    ++steps_;
    const std::string kind = track_.stage().kind;
    const int before = track_.current();
    if (track_.open() && kind == kReleaseBlock) {
      const std::vector<bool> held = Held(world);
      placed_sum_ += SlotsFilled(world, held) - stage_from_;
      finished_ = current_ >= 0 && Placed(world, held, static_cast<size_t>(current_),
                                          slots_[static_cast<size_t>(slot_)]);
    }
    if (track_.open()) {
      track_.Observe(OpenMeasure(layout, world), false);
    } else {
      bool ended = false;
      const double progress = ClosedProgress(layout, world, &ended);
      track_.Observe(progress, ended);
    }
    if (track_.current() != before) {
      if (kind == kReleaseBlock && current_ >= 0) {
        blocks_[static_cast<size_t>(current_)].done = true;
        slots_[static_cast<size_t>(slot_)].filled = true;
        current_ = -1;
      }
      StartStage(layout, world);
    }
    return "";
  }

  // The current stage's target in each module's heading frame. Reaching
  // and latching: the bearing of the block from the module. Bringing and
  // releasing: the way from the block to its slot, a unit bearing while
  // more than a module away and falling to zeros on the slot, so that the
  // controller can tell the block has arrived and let it go (with the
  // bearing alone, elites dragged the block past its slot). Zeros once the
  // last stage's block lies placed: nothing is left to steer to.
  std::array<double, 2> Sense(const CreatureLayout& layout, const CreatureWorld& world,
                              int joint) const override {
    if (current_ < 0 || finished_)
      return {0.0, 0.0};
    const Eigen::Vector3d block = world.Box(blocks_[static_cast<size_t>(current_)].box).com;
    const std::string& kind = track_.stage().kind;
    if (kind == kReachBlock || kind == kLatchBlock)
      return BearingSense(layout, world, joint, block);
    return ArrivalSense(layout, world, joint, block,
                        slots_[static_cast<size_t>(slot_)].pose.translation(),
                        config_.module_size_m);
  }

  TaskScore Score(const CreatureLayout& layout, const CreatureWorld& world) const override {
    const double s = config_.module_size_m;
    const double open = track_.open() ? OpenMeasure(layout, world) : 0.0;
    TaskScore score{track_.Fitness(open),
                    DisplacementMetrics(start_, CentreOfMass(layout, world), s)};
    for (Metric& m : track_.Metrics(open))
      score.metrics.push_back(std::move(m));
    const std::vector<bool> held = Held(world);
    score.metrics.push_back({"blocks_placed", static_cast<double>(SlotsFilled(world, held))});
    score.metrics.push_back(
        {"blocks_held_at_end", static_cast<double>(std::count(held.begin(), held.end(), true))});
    score.metrics.push_back({"welds_formed", static_cast<double>(welds_formed_)});
    // Each slot's block by the least summed distance, at the end.
    std::vector<std::vector<double>> cost;
    for (const Slot& slot : slots_) {
      std::vector<double>& row = cost.emplace_back();
      for (const Block& block : blocks_)
        row.push_back((world.Box(block.box).com - slot.pose.translation()).norm() / s);
    }
    const std::vector<int> match = OptimalSlots(cost);
    score.metrics.push_back({"mean_slot_distance_modules",
                             AssignmentCost(cost, match) / static_cast<double>(slots_.size())});
    return score;
  }

  std::string Stage() const override {
    if (current_ < 0)
      return track_.Describe();
    return fmt::format("{} (block {} to slot {})", track_.Describe(), current_ + 1, slot_ + 1);
  }

  std::vector<GoalSlot> GoalSlots() const override {
    std::vector<GoalSlot> slots;
    for (const Slot& slot : slots_)
      slots.push_back({slot.pose, size_});
    return slots;
  }

  // Each block placed on some slot now, by its box.
  std::vector<bool> PlacedBoxes(const CreatureWorld& world) const override {
    const std::vector<bool> held = Held(world);
    std::vector<bool> placed(static_cast<size_t>(world.BoxCount()), false);
    for (size_t b = 0; b < blocks_.size(); ++b) {
      for (const Slot& slot : slots_) {
        if (Placed(world, held, b, slot))
          placed[static_cast<size_t>(blocks_[b].box)] = true;
      }
    }
    return placed;
  }

 private:
  struct Block {
    int box = -1;  // the world's box index
    // Its centre when a weld on it last ended (a release or a break):
    // none while no weld has held it and let it go.
    std::optional<Eigen::Vector3d> let_go_at;
    bool done = false;  // its RELEASE_BLOCK stage completed
  };
  struct Slot {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // the block's centre and axes there
    bool filled = false;  // a RELEASE_BLOCK stage placed a block there
  };

  // The blocks whose RELEASE_BLOCK stage completed.
  double BlocksDone() const {
    return static_cast<double>(std::count_if(blocks_.begin(), blocks_.end(), [](const Block& b) {
      return b.done;
    }));
  }

  Block* OfBox(int box) {
    for (Block& block : blocks_) {
      if (block.box == box)
        return &block;
    }
    return nullptr;
  }

  // By block: whether a weld holds it now.
  std::vector<bool> Held(const CreatureWorld& world) const {
    std::vector<bool> held(blocks_.size(), false);
    for (const WeldState& weld : world.Welds()) {
      for (size_t b = 0; b < blocks_.size(); ++b) {
        if (weld.other.block == blocks_[b].box || weld.latching.block == blocks_[b].box)
          held[b] = true;
      }
    }
    return held;
  }

  // On the slot now, welded no more, and let go near it: within twice the
  // placing distance of its centre, so that it got there carried (a block
  // let go elsewhere and pushed there does not count).
  bool Placed(const CreatureWorld& world, const std::vector<bool>& held, size_t block,
              const Slot& slot) const {
    const std::optional<Eigen::Vector3d>& let_go = blocks_[block].let_go_at;
    return let_go.has_value() && !held[block] &&
           (*let_go - slot.pose.translation()).norm() <=
               2 * spec_.place_tolerance_modules * config_.module_size_m &&
           OnSlot(world.Box(blocks_[block].box).pose, slot.pose, spec_, config_.module_size_m);
  }

  // The slots a placed block lies on now.
  int SlotsFilled(const CreatureWorld& world, const std::vector<bool>& held) const {
    int filled = 0;
    for (const Slot& slot : slots_) {
      for (size_t b = 0; b < blocks_.size(); ++b) {
        if (Placed(world, held, b, slot)) {
          ++filled;
          break;
        }
      }
    }
    return filled;
  }

  double Reach(const CreatureLayout& layout, const CreatureWorld& world) const {
    return CreatureToBox(layout, world, world.Box(blocks_[static_cast<size_t>(current_)].box),
                         size_, config_.module_size_m);
  }

  double SlotDistance(const CreatureWorld& world) const {
    return (world.Box(blocks_[static_cast<size_t>(current_)].box).com -
            slots_[static_cast<size_t>(slot_)].pose.translation())
        .norm();
  }

  // A closed stage's share of the way, and whether its condition holds.
  // A distance stage runs from where it stood when the stage began to its
  // goal_modules.
  double ClosedProgress(const CreatureLayout& layout, const CreatureWorld& world,
                        bool* ended) const {
    if (current_ < 0)
      return 0.0;  // every slot is filled
    const StageSpec& stage = track_.stage();
    const double goal = stage.goal_modules * config_.module_size_m;
    const auto share = [&](double from, double now) {
      *ended = now <= goal;
      return from > goal ? (from - now) / (from - goal) : 1.0;
    };
    if (stage.kind == kReachBlock)
      return share(stage_from_, Reach(layout, world));
    if (stage.kind == kBringBlock)
      return share(stage_from_, SlotDistance(world));
    const std::vector<bool> held = Held(world);
    const auto b = static_cast<size_t>(current_);
    *ended = stage.kind == kLatchBlock ? held[b]
                                       : Placed(world, held, b, slots_[static_cast<size_t>(slot_)]);
    return *ended ? 1.0 : 0.0;
  }

  // The open stage's measure (module units, or a count), from where it
  // stood when the stage began. The open RELEASE_BLOCK's counts the slots
  // filled beyond those the earlier RELEASE_BLOCK stages filled (so that
  // the block it releases counts even if it let go on the step it
  // arrived): half that count now, and half its mean over the rest of the
  // motion from the step the stage began. A block placed at once and left
  // there scores 1; placed on the last step, a half; placed early and taken
  // up again, less than a half: the way to placing it sooner and letting
  // it lie.
  double OpenMeasure(const CreatureLayout& layout, const CreatureWorld& world) const {
    const std::string& kind = track_.stage().kind;
    const std::vector<bool> held = Held(world);
    if (kind == kReleaseBlock) {
      const long rest = config_.MotionSteps() - release_start_step_;
      const double mean = rest > 0 ? placed_sum_ / static_cast<double>(rest) : 0.0;
      return (SlotsFilled(world, held) - stage_from_ + mean) / 2;
    }
    if (current_ < 0)
      return 0.0;
    const double s = config_.module_size_m;
    if (kind == kReachBlock)
      return (stage_from_ - Reach(layout, world)) / s;
    if (kind == kBringBlock)
      return (stage_from_ - SlotDistance(world)) / s;
    return held[static_cast<size_t>(current_)] ? 1.0 : 0.0;
  }

  // As a stage begins: picks the next block and its slot if none is
  // current, and notes where the stage's measure starts from.
  void StartStage(const CreatureLayout& layout, const CreatureWorld& world) {
    if (current_ < 0)
      ChooseBlock(layout, world);
    const std::string& kind = track_.stage().kind;
    if (track_.open() && kind == kReleaseBlock) {
      stage_from_ = BlocksDone();
      release_start_step_ = steps_;
    } else if (current_ < 0)
      stage_from_ = 0.0;
    else if (kind == kReachBlock)
      stage_from_ = Reach(layout, world);
    else if (kind == kBringBlock)
      stage_from_ = SlotDistance(world);
  }

  // Whether another free slot lies below slot k (a stack's lower level,
  // under its footprint): k's block has nothing to stand on yet.
  bool Unsupported(size_t k) const {
    const Eigen::Vector3d& centre = slots_[k].pose.translation();
    for (size_t j = 0; j < slots_.size(); ++j) {
      const Eigen::Vector3d& other = slots_[j].pose.translation();
      if (j != k && !slots_[j].filled && other.z() < centre.z() - size_.z() / 2 &&
          (other - centre).head<2>().norm() < size_.x())
        return true;
    }
    return false;
  }

  // The blocks not yet placed matched to the free slots by the least
  // summed distance; of the matched blocks whose slot has what it stands
  // on (a stack is built from the ground up), the one nearest the creature.
  void ChooseBlock(const CreatureLayout& layout, const CreatureWorld& world) {
    std::vector<int> free_slots, open_blocks;
    for (size_t k = 0; k < slots_.size(); ++k) {
      if (!slots_[k].filled)
        free_slots.push_back(static_cast<int>(k));
    }
    for (size_t b = 0; b < blocks_.size(); ++b) {
      if (!blocks_[b].done)
        open_blocks.push_back(static_cast<int>(b));
    }
    if (free_slots.empty())
      return;
    std::vector<std::vector<double>> cost;
    for (int k : free_slots) {
      std::vector<double>& row = cost.emplace_back();
      for (int b : open_blocks) {
        row.push_back((world.Box(blocks_[static_cast<size_t>(b)].box).com -
                       slots_[static_cast<size_t>(k)].pose.translation())
                          .norm());
      }
    }
    const std::vector<int> match = OptimalSlots(cost);
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < free_slots.size(); ++k) {
      if (Unsupported(static_cast<size_t>(free_slots[k])))
        continue;
      const int b = open_blocks[static_cast<size_t>(match[k])];
      const double reach =
          CreatureToBox(layout, world, world.Box(blocks_[static_cast<size_t>(b)].box), size_,
                        config_.module_size_m);
      if (reach < nearest) {
        nearest = reach;
        current_ = b;
        slot_ = free_slots[k];
      }
    }
  }

  const SimConfig config_;
  const BuildSpec spec_;
  StageTrack track_;
  Eigen::Vector3d size_ = Eigen::Vector3d::Ones();
  std::vector<Block> blocks_;
  std::vector<Slot> slots_;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  size_t events_seen_ = 0;
  int welds_formed_ = 0;
  int current_ = -1;  // the current block, or -1 when every slot is filled
  int slot_ = -1;     // its slot
  // Where the current stage's measure starts: the reach or the block's
  // distance to its slot (m), or the blocks done (the open RELEASE_BLOCK).
  double stage_from_ = 0.0;
  // Whether the open RELEASE_BLOCK's block lies placed, as of the last step.
  bool finished_ = false;
  long steps_ = 0;               // motion steps observed
  long release_start_step_ = 0;  // the step the open RELEASE_BLOCK began in
  double placed_sum_ = 0.0;      // its count of slots filled, summed over its steps
};

// The cosine of CubeTurn.
double CubeTurnCosine(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  static const std::vector<Eigen::Matrix3d> kSymmetries = CubeSymmetries();
  const Eigen::Matrix3d relative = a.transpose() * b;
  double best = -1.0;
  for (const Eigen::Matrix3d& symmetry : kSymmetries)
    best = std::max(best, ((relative * symmetry).trace() - 1) / 2);
  return std::clamp(best, -1.0, 1.0);
}

}  // namespace

double CubeTurn(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return std::acos(CubeTurnCosine(a, b));
}

bool OnSlot(const Eigen::Isometry3d& block, const Eigen::Isometry3d& slot, const BuildSpec& spec,
            double module_size_m) {
  return (block.translation() - slot.translation()).norm() <=
             spec.place_tolerance_modules * module_size_m &&
         CubeTurnCosine(block.linear(), slot.linear()) >=
             portable::Cos(spec.place_tolerance_deg * std::numbers::pi / 180);
}

Eigen::Isometry3d BlockWorldPose(const Eigen::Vector3d& front, const BlockPose& pose,
                                 const BuildSpec& spec, double module_size_m) {
  const double s = module_size_m;
  Eigen::Isometry3d world = Eigen::Isometry3d::Identity();
  const double yaw = pose.yaw_deg * std::numbers::pi / 180;
  const double c = portable::Cos(yaw), sin = portable::Sin(yaw);
  world.linear() << c, -sin, 0, sin, c, 0, 0, 0, 1;
  world.translation() = front + Eigen::Vector3d(pose.x_modules * s, pose.y_modules * s,
                                                (pose.z_modules + spec.block_size_modules / 2) * s);
  return world;
}

namespace {

const bool kRegistered =
    RegisterTask(BuildSpec::kKind, [](const SimConfig& config, int) -> std::unique_ptr<Task> {
      return std::make_unique<BuildTask>(config);
    });

}  // namespace
}  // namespace molecube::sim
