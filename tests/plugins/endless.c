/* A planar estimator whose step never returns (for the service's job timeout). */
#include "planar_test_plugin.h"

static mcb_status endless_step(void* state, const void* step, mcb_belief* b, mcb_error* err) {
  volatile unsigned long spins = 0;
  (void)state;
  (void)step;
  (void)b;
  (void)err;
  for (;;) ++spins;
  return MCB_OK;
}

MCB_TEST_PLANAR_PLUGIN("endless", NULL, 0, endless_step)
