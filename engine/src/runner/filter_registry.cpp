// FilterRegistry::BuiltIn(): the built-in filters of every robot (the rest of the registry is
// robot-independent, spec/filter_type.cpp).
#include "mcb/runner/filter_registry.h"
#include "spec/point_builder.h"

namespace mcb {

FilterRegistry FilterRegistry::BuiltIn() {
  FilterRegistry r;
  for (auto infos : {RailFilterInfos(), PlanarFilterInfos()})
    for (FilterInfo& info : infos) r.Add(std::move(info));
  return r;
}

}  // namespace mcb
