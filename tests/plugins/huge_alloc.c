/* A planar estimator that allocates and touches 10 GiB in create (for the job memory limit). */
#include "planar_test_plugin.h"

static mcb_status huge_create(const mcb_create_args* args, void** state, mcb_error* err) {
  const size_t bytes = (size_t)10 << 30;
  char* p = (char*)malloc(bytes);
  size_t i;
  (void)args;
  if (p == NULL) {
    strcpy(err->message, "malloc of 10 GiB failed");
    return MCB_ERROR;
  }
  for (i = 0; i < bytes; i += 4096) p[i] = (char)i;
  *state = p;
  return MCB_OK;
}

static mcb_status huge_step(void* state, const void* step, mcb_belief* b, mcb_error* err) {
  (void)state;
  (void)err;
  test_odometry_belief((const mcb_planar_step*)step, b);
  return MCB_OK;
}

MCB_PLUGIN_ENTRY(host, registrar, abi, err) {
  mcb_estimator_def def;
  *abi = MCB_PLUGIN_ABI_VERSION;
  memset(&def, 0, sizeof def);
  def.type_name = "huge-alloc";
  def.robot = MCB_ROBOT_PLANAR;
  def.doc = "allocates 10 GiB";
  def.create = huge_create;
  def.step = huge_step;
  def.destroy = test_destroy;
  return host->register_estimator(registrar, &def, err);
}
