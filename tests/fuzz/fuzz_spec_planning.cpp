// Job spec planning (runner/job_spec.h, PlanJob) against the real data root and the bundled
// scenarios, with the service's limits: any bytes -> a plan or an InputError. One DataCache
// lives across inputs (as the service's Planner keeps one), so fitted models are built once.
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "fuzz_target.h"
#include "mcb/core/data_cache.h"
#include "mcb/runner/job_spec.h"

namespace {

struct Fixture {
  std::unique_ptr<mcb::DataRoot> data;
  std::unique_ptr<mcb::ScenarioCatalog> catalog;
  mcb::DataCache cache;
  mcb::JobLimits limits;
};

Fixture& Shared() {
  static Fixture* f = [] {
    auto* fx = new Fixture;
    auto root = mcb::DataRoot::Find("");
    auto catalog = mcb::ScenarioCatalog::Load(mcb::ScenarioCatalog::DefaultDir());
    if (!root.ok() || !catalog.ok()) {
      std::fprintf(stderr, "fuzz_spec_planning: no data root or catalog\n");
      std::abort();
    }
    fx->data = std::make_unique<mcb::DataRoot>(*root);
    fx->catalog = std::make_unique<mcb::ScenarioCatalog>(*catalog);
    fx->limits.max_points = 50;  // the planner's cost grows with points; keep inputs fast
    fx->limits.max_spec_bytes = 64 << 10;
    return fx;
  }();
  return *f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Fixture& f = Shared();
  auto plan = mcb::PlanJob(mcb::fuzz::AsText(data, size), *f.data, *f.catalog, f.limits, f.cache);
  if (!plan.ok() && plan.error().message.empty()) mcb::fuzz::Finding();
  return 0;
}
