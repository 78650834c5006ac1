/* A planar estimator that sleeps `step_s` seconds in every step and then reports the odometry
 * pose: a real job whose trials take as long as a test needs, without using the CPU (for the
 * service's Retry-After before any job has an ETA). */
#define _POSIX_C_SOURCE 199309L
#include <time.h>

#include "planar_test_plugin.h"

static const mcb_param_def kParams[] = {
    {"step_s", MCB_PARAM_DOUBLE, 0.05, 0.0, 10.0, "s", "how long each step sleeps", NULL}};

static mcb_status slow_step(void* state, const void* step, mcb_belief* b, mcb_error* err) {
  const double s = ((test_state*)state)->params[0];
  struct timespec ts;
  (void)err;
  ts.tv_sec = (time_t)s;
  ts.tv_nsec = (long)((s - (double)ts.tv_sec) * 1e9);
  while (nanosleep(&ts, &ts) != 0) {
  }
  test_odometry_belief((const mcb_planar_step*)step, b);
  return MCB_OK;
}

MCB_TEST_PLANAR_PLUGIN("slow-step", kParams, 1, slow_step)
