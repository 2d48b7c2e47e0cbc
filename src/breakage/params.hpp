#pragma once
// The breakage criterion's parameters (docs/fem.md): the rock, how a body is supported, and
// the decision's criterion and thresholds. Plain data, free of Eigen, so that case descriptions can hold
// them.
#include "breakage/hoek_brown.hpp"

namespace talus::breakage {

enum class Support {
  kPaper,        // reference: the two weakest contacts pinned (two contacts: pin + roller), others loads
  kPaperRoller,  // the same two: the weakest pinned, the other on a roller along the line joining them
  kEquilibrium,  // every contact a load, the net force and moment balanced by the body's inertia
};
enum class Criterion { kRat, kInd, kBoth };

struct BreakageParams {
  HoekBrown rock;
  Support support = Support::kPaper;
  Criterion criterion = Criterion::kRat;
  double rat_f = 0.4;          // critical Rat
  double ind_f = 1.0;          // critical Ind (the reference gives no default; 1.0 is this code's choice)
  bool count_by_area = false;  // Rat and Ind by element area instead of element count
  // The line fit's weights are 1 / max(SF, weight_floor) (docs/fem.md): no plastic element
  // outweighs another by more than 1 / weight_floor. Elements in the thin band just above the tensile
  // cut-off have a shear SF near 0 (the reported SF is floored at kSafetyFloor = 1e-3 only), and with
  // weights 1 / SF a handful of them would decide the line alone. In (0, 1].
  double weight_floor = 0.1;
  FrictionStress friction_stress = FrictionStress::kElement;
};

}  // namespace talus::breakage
