/* Shared by the small planar test plugins (tests/plugins/): an entry point registering one
 * planar estimator whose create() keeps its parameters and whose step() the plugin defines. */
#ifndef MCB_TESTS_PLUGINS_PLANAR_TEST_PLUGIN_H_
#define MCB_TESTS_PLUGINS_PLANAR_TEST_PLUGIN_H_

#include <stdlib.h>
#include <string.h>

#include "mcbench/estimator_plugin.h"

typedef struct test_state {
  double params[4];
  const mcb_host_api* host;
  mcb_rng* rng;
} test_state;

static inline mcb_status test_create(const mcb_create_args* args, void** state, mcb_error* err) {
  test_state* s = (test_state*)calloc(1, sizeof(test_state));
  uint32_t i;
  (void)err;
  for (i = 0; i < args->param_count && i < 4; ++i) s->params[i] = args->params[i];
  s->host = args->host;
  s->rng = args->rng;
  *state = s;
  return MCB_OK;
}

static inline void test_destroy(void* state) { free(state); }

/* The odometry pose with covariance 0.01 I. */
static inline void test_odometry_belief(const mcb_planar_step* in, mcb_belief* b) {
  int i;
  b->mean[0] = in->odom_x_m;
  b->mean[1] = in->odom_y_m;
  b->mean[2] = in->odom_heading_rad;
  for (i = 0; i < 9; ++i) b->covariance[i] = (i % 4 == 0) ? 0.01 : 0.0;
}

#define MCB_TEST_PLANAR_PLUGIN(TYPE, PARAMS, PARAM_COUNT, STEP_FN)                       \
  MCB_PLUGIN_ENTRY(host, registrar, abi, err) {                                           \
    mcb_estimator_def def;                                                                \
    *abi = MCB_PLUGIN_ABI_VERSION;                                                        \
    if (host->abi_version != MCB_PLUGIN_ABI_VERSION) return MCB_ERROR;                    \
    memset(&def, 0, sizeof def);                                                          \
    def.type_name = TYPE;                                                                 \
    def.robot = MCB_ROBOT_PLANAR;                                                         \
    def.doc = "test plugin";                                                              \
    def.params = PARAMS;                                                                  \
    def.param_count = PARAM_COUNT;                                                        \
    def.create = test_create;                                                             \
    def.step = STEP_FN;                                                                   \
    def.destroy = test_destroy;                                                           \
    return host->register_estimator(registrar, &def, err);                                \
  }

#endif /* MCB_TESTS_PLUGINS_PLANAR_TEST_PLUGIN_H_ */
