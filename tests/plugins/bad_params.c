/* A plugin whose parameter table has min > max (the host refuses the whole library). */
#include "planar_test_plugin.h"

static const mcb_param_def kParams[] = {
    {"gain", MCB_PARAM_DOUBLE, 1.0, 5.0, 2.0, "", "min above max", NULL}};

static mcb_status bad_step(void* state, const void* step, mcb_belief* b, mcb_error* err) {
  (void)state;
  (void)err;
  test_odometry_belief((const mcb_planar_step*)step, b);
  return MCB_OK;
}

MCB_TEST_PLANAR_PLUGIN("bad-params", kParams, 1, bad_step)
