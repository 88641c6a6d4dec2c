// Body descriptors: numbers that say what shape a creature has, computed
// from its genome alone (no physics), for quality-diversity search
// (MAP-Elites bins its archive by two or three of them) and for reports.
// Each is a pure function of a valid genome (CheckTree OK).
//
// They follow the morphological measures of Miras, Haasdijk, Glette and
// Eiben, "Effects of selection preferences on evolved robot morphologies and
// behaviours", ALIFE 2018 (also used by Revolve), adapted from their planar
// bodies of 4-slot modules to molecube trees on the 3D lattice, where a
// module has 6 faces, one of which holds its parent:
//   size        Miras's m: the module count;
//   limbs       the branches leaving the root (the "limb count"; Miras's
//               "limbs" counts leaves, given here as leaf_count);
//   longest limb  the most modules on a path from the root to a leaf, root
//               excluded (Miras's "length of limbs" measures chains instead);
//   branching   Miras's B = b / b_max: b modules with two or more children,
//               b_max = floor((m - 1) / 2), the most a tree of m modules can
//               have; 0 below 3 modules;
//   proportion  Miras's P, the shortest over the longest side of the bounding
//               box of the assembled body, in lattice cells, in 3D;
//   symmetry    Miras's S, the share of modules off a mirror plane through the
//               root whose mirror cell also holds a module, the better of the
//               two upright planes x = 0 and y = 0 (Miras's planes are those of
//               a flat body; the horizontal one would call every flat body
//               symmetric); 1 when no module is off the plane.
#pragma once

#include <optional>
#include <string_view>

#include "common/genome.h"

namespace molecube {

int ModuleCount(const Genome& genome);
int LimbCount(const Genome& genome);
int LeafCount(const Genome& genome);  // modules without children; the root alone is one
int LongestLimb(const Genome& genome);
double Branching(const Genome& genome);
double Proportion(const Genome& genome);
double Symmetry(const Genome& genome);

// The descriptors by name, for configs and reports.
enum class Descriptor {
  kModuleCount,
  kLimbCount,
  kLongestLimb,
  kBranching,
  kProportion,
  kSymmetry,
};
inline constexpr int kDescriptorCount = 6;
// "module_count", "limb_count", "longest_limb", "branching", "proportion", "symmetry".
std::string_view DescriptorName(Descriptor d);
std::optional<Descriptor> DescriptorByName(std::string_view name);
double DescriptorValue(Descriptor d, const Genome& genome);

}  // namespace molecube
