#pragma once
// Contact law "hertz_mindlin": Hertz normal force and Mindlin (no-slip) tangential stiffness with
// Mohr-Coulomb slip and viscous dashpots -- the nonlinear contact seed 000 names as its next step.
#include <memory>

#include "model/contact_law.h"

namespace rockdem {

std::unique_ptr<ContactLaw> make_hertz_mindlin_contact(const ContactParams& params);

}  // namespace rockdem
