#pragma once
// Bond law "parallel_bond" (Potyondy & Cundall 2004, Int. J. Rock Mech. Min. Sci. 41:1329; seed 000
// eq. 1-2; seed 001 Fig. 1): a cemented disk of radius R-bar between two spheres carrying a normal and
// a shear force, a twisting and a bending moment, updated incrementally, acting in parallel with the
// contact law and breaking when the peripheral tensile or shear stress exceeds the bond's strength.
#include <memory>

#include "model/bond_law.h"

namespace rockdem {

std::unique_ptr<BondLaw> make_parallel_bond(const BondParams& params);

}  // namespace rockdem
