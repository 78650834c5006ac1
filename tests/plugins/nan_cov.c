/* A planar estimator whose covariance is NaN (the trial loop must reject it). */
#include <math.h>

#include "planar_test_plugin.h"

static mcb_status nan_step(void* state, const void* step, mcb_belief* b, mcb_error* err) {
  (void)state;
  (void)err;
  test_odometry_belief((const mcb_planar_step*)step, b);
  b->covariance[4] = NAN;
  return MCB_OK;
}

MCB_TEST_PLANAR_PLUGIN("nan-cov", NULL, 0, nan_step)
