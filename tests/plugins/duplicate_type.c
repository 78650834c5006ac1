/* A plugin that registers the same planar type twice (and ignores the host's refusal). */
#include "planar_test_plugin.h"

static mcb_status dup_step(void* state, const void* step, mcb_belief* b, mcb_error* err) {
  (void)state;
  (void)err;
  test_odometry_belief((const mcb_planar_step*)step, b);
  return MCB_OK;
}

MCB_PLUGIN_ENTRY(host, registrar, abi, err) {
  mcb_estimator_def def;
  *abi = MCB_PLUGIN_ABI_VERSION;
  memset(&def, 0, sizeof def);
  def.type_name = "twin";
  def.robot = MCB_ROBOT_PLANAR;
  def.create = test_create;
  def.step = dup_step;
  def.destroy = test_destroy;
  host->register_estimator(registrar, &def, err);
  host->register_estimator(registrar, &def, err);
  return MCB_OK;
}
