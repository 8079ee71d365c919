// The model registry: the one place to edit when a contact or bond law is added (as LAMMPS'
// gran_sub_mod_register.cpp). An unknown name is an error that lists the available ones.
#include <fmt/format.h>

#include <stdexcept>
#include <utility>

#include "model/bond_law.h"
#include "model/contact_law.h"
#include "model/hertz_mindlin.h"
#include "model/linear.h"
#include "model/parallel_bond.h"

namespace rockdem {
namespace {

using ContactFactory = std::unique_ptr<ContactLaw> (*)(const ContactParams&);
using BondFactory = std::unique_ptr<BondLaw> (*)(const BondParams&);

const std::pair<const char*, ContactFactory> kContactLaws[] = {
    {"linear", &make_linear_contact},
    {"hertz_mindlin", &make_hertz_mindlin_contact},
};

const std::pair<const char*, BondFactory> kBondLaws[] = {
    {"parallel_bond", &make_parallel_bond},
};

template <class Table>
std::vector<std::string> names_of(const Table& table) {
  std::vector<std::string> out;
  for (const auto& entry : table) out.emplace_back(entry.first);
  return out;
}

template <class Table, class Params>
auto make_from(const Table& table, const Params& params, const char* what) {
  for (const auto& entry : table) {
    if (params.law == entry.first) return entry.second(params);
  }
  throw std::invalid_argument(fmt::format("unknown {} law '{}'; available: {}", what, params.law,
                                          fmt::join(names_of(table), ", ")));
}

}  // namespace

std::unique_ptr<ContactLaw> make_contact_law(const ContactParams& params) {
  return make_from(kContactLaws, params, "contact");
}
std::vector<std::string> contact_law_names() { return names_of(kContactLaws); }

std::unique_ptr<BondLaw> make_bond_law(const BondParams& params) { return make_from(kBondLaws, params, "bond"); }
std::vector<std::string> bond_law_names() { return names_of(kBondLaws); }

}  // namespace rockdem
