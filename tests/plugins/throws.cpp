// A planar estimator whose step throws a C++ exception across the C ABI (a plugin bug the host
// must survive: the trial fails, the process does not).
#include <stdexcept>

#include "planar_test_plugin.h"

static mcb_status throws_step(void*, const void*, mcb_belief*, mcb_error*) {
  throw std::runtime_error("plugin bug");
}

MCB_TEST_PLANAR_PLUGIN("throws", nullptr, 0, throws_step)
