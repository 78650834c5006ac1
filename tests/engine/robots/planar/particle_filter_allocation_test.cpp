// Once sized, a particle filter step (Predict, Update with several sightings, resampling or not,
// Estimate) allocates nothing: every heap allocation of this test binary is counted, through
// malloc and realloc themselves (Eigen's arrays call malloc directly, std::vector through
// operator new, which calls malloc), or through the sanitizers' allocation hook when the binary
// runs under ASan or TSan (which provide malloc themselves).
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>

#include "mcb/robots/planar/particle_filter.h"
#include "support/circle_drive.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define MCB_TEST_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define MCB_TEST_SANITIZED 1
#endif

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#ifdef MCB_TEST_SANITIZED
#include <sanitizer/allocator_interface.h>
namespace {
void CountAllocation(const volatile void*, std::size_t) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
void IgnoreFree(const volatile void*) {}
[[maybe_unused]] const int g_hooked =
    __sanitizer_install_malloc_and_free_hooks(CountAllocation, IgnoreFree);
}  // namespace
#else
// glibc's own entry points, under the names it exports for interposers like this one.
extern "C" void* __libc_malloc(std::size_t n);
extern "C" void* __libc_realloc(void* p, std::size_t n);
extern "C" void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
#endif

namespace mcb {
namespace {

struct Counts {
  long allocations = 0;
  int resampled = 0, kept = 0, recovered = 0, tempered = 0;
};

// A robot driving a circle between four beacons, seeing three of them every step.
Counts StepAndCount(RecoveryType recovery) {
  ParticleFilterParams p;
  p.particles = 500;
  p.motion.type = MotionModelType::kOdometry;
  p.recovery.type = recovery;
  p.recovery.alpha_fast = 0.5;  // augmented: react within the test's steps
  const BeaconMap map = testing::CircleBeacons();
  PlanarParticleFilter pf(p, map, Pose2{}, MakeFreeSpace(nullptr, map, 1.0));
  Rng init = MakeStream(7, 0, Purpose::kInit);
  Rng rng = MakeStream(7, 0, Purpose::kFilter);
  pf.InitAroundPose(Pose2{1.0, 0.0, 1.5707963}, init);
  Counts c;
  PlanarStep prev;
  prev.odom = {1.0, 0.0, 1.5707963};
  for (int k = 1; k <= 60; ++k) {
    if (k == 20) c.allocations = -g_allocations.load();  // after the warm-up steps
    const PlanarStep cur = testing::CircleStep(k);
    pf.Predict(prev, cur, rng);
    BeaconSighting s[3];
    testing::CircleSightings(map, cur, k, 7, s);
    const UpdateReport u = pf.Update(s, 3, rng, cur.time_s);
    pf.Estimate();
    if (k >= 20) {
      (u.resampled ? c.resampled : c.kept) += 1;
      c.recovered += u.recovered ? 1 : 0;
      c.tempered += u.stages > 1 ? 1 : 0;
    }
    prev = cur;
  }
  c.allocations += g_allocations.load();
  return c;
}

TEST(ParticleFilterAllocation, AStepAllocatesNothingOnceSized) {
  for (const RecoveryType recovery : {RecoveryType::kNone, RecoveryType::kAugmented}) {
    SCOPED_TRACE(static_cast<int>(recovery));
    const Counts c = StepAndCount(recovery);
    EXPECT_EQ(c.allocations, 0);
    EXPECT_GT(c.resampled, 0);  // both paths of the update ran in the counted steps
    EXPECT_GT(c.kept, 0);
    EXPECT_GT(c.tempered, 0);  // and the progressive correction (the off sightings)
  }
  // And the counter counts.
  const long before = g_allocations.load();
  Eigen::ArrayXd a(100);
  a.setZero();
  EXPECT_GE(g_allocations.load(), before + 1);
  EXPECT_EQ(a.sum(), 0.0);
}

}  // namespace
}  // namespace mcb
