/* A plugin written in C99 against estimator_plugin.h alone: a rail estimator that reports its
 * prior. The test builds it and checks that it exports only the entry point. */
#include <stdlib.h>

#include "mcbench/estimator_plugin.h"

typedef struct prior_state {
  double x_m, var_m2;
} prior_state;

static mcb_status prior_create(const mcb_create_args* args, void** state, mcb_error* err) {
  prior_state* s = (prior_state*)malloc(sizeof(prior_state));
  (void)err;
  if (s == NULL) return MCB_ERROR;
  s->x_m = args->rail->init_x_m;
  s->var_m2 = args->rail->init_sigma_m * args->rail->init_sigma_m;
  *state = s;
  return MCB_OK;
}

static mcb_status prior_step(void* state, const void* step, mcb_belief* belief, mcb_error* err) {
  const prior_state* s = (const prior_state*)state;
  int i;
  (void)step;
  (void)err;
  for (i = 0; i < 9; ++i) belief->covariance[i] = 0.0;
  belief->mean[0] = s->x_m;
  belief->mean[1] = belief->mean[2] = 0.0;
  belief->covariance[0] = s->var_m2;
  return MCB_OK;
}

static void prior_destroy(void* state) { free(state); }

MCB_PLUGIN_ENTRY(host, registrar, abi, err) {
  mcb_estimator_def def;
  *abi = MCB_PLUGIN_ABI_VERSION;
  if (host->abi_version != MCB_PLUGIN_ABI_VERSION) return MCB_ERROR;
  def.type_name = "c-prior";
  def.robot = MCB_ROBOT_RAIL;
  def.doc = "reports the prior (C test plugin)";
  def.params = NULL;
  def.param_count = 0;
  def.create = prior_create;
  def.step = prior_step;
  def.destroy = prior_destroy;
  return host->register_estimator(registrar, &def, err);
}
