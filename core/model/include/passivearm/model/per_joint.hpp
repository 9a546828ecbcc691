// Per-joint option lists: empty (every joint gets the fallback), one entry (every joint), or one
// entry per joint.
#pragma once

#include <string>
#include <vector>

#include "passivearm/model/types.hpp"

namespace passivearm {

// Throws InvalidInput naming `field` (or `field[i]`) unless the list has 0, 1 or n entries,
// each finite and at least `minimum` (strictly above it if `strict`).
void ValidatePerJoint(const std::vector<double>& values, int n, const std::string& field,
                      double minimum, bool strict, const std::string& what);

// The list expanded to n entries, `fallback` where it is empty.
void ExpandPerJoint(const std::vector<double>& values, int n, double fallback, Vector& out);

}  // namespace passivearm
