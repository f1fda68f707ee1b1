#include "policy/act_procedures.h"

#include "policy/vins_shoot.h"

namespace lfd {
namespace {

const ActProcedureEntry kProcedures[] = {
    {kVinsShootProcedure, make_vins_shoot},  // VINS (learners/vins), Luo et al. 2020
};

}  // namespace

const ActProcedureEntry* find_act_procedure(const std::string& name) {
  for (const ActProcedureEntry& e : kProcedures)
    if (name == e.name) return &e;
  return nullptr;
}

std::vector<std::string> act_procedure_names() {
  std::vector<std::string> out;
  for (const ActProcedureEntry& e : kProcedures) out.emplace_back(e.name);
  return out;
}

}  // namespace lfd
