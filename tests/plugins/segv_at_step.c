/* A planar estimator that dies of SIGSEGV at step `step` (for the service's crash isolation). */
#include <signal.h>

#include "planar_test_plugin.h"

static const mcb_param_def kParams[] = {
    {"step", MCB_PARAM_INT, 0.0, 0.0, 1e9, "", "the step at which to segfault", NULL}};

static mcb_status segv_step(void* state, const void* step, mcb_belief* b, mcb_error* err) {
  const mcb_planar_step* in = (const mcb_planar_step*)step;
  (void)err;
  if ((double)in->index == ((test_state*)state)->params[0]) raise(SIGSEGV);
  test_odometry_belief(in, b);
  return MCB_OK;
}

MCB_TEST_PLANAR_PLUGIN("segv-at-step", kParams, 1, segv_step)
