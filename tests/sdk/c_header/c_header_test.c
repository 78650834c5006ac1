/* Compiled as strict C99: the plugin header must be plain C. Checks a few ABI facts too. */
#include <stdio.h>

#include "mcbench/estimator_plugin.h"

int main(void) {
  mcb_error err;
  mcb_belief belief;
  mcb_param_def def;
  mcb_plugin_init_fn init = 0;
  int failures = 0;
  (void)init;
  err.message[0] = '\0';
  belief.mean[0] = 0.0;
  def.name = "x";
  if (MCB_PLUGIN_ABI_VERSION != 2u) {
    puts("unexpected ABI version");
    ++failures;
  }
  if (sizeof(err.message) != MCB_ERROR_CAPACITY) {
    puts("mcb_error size");
    ++failures;
  }
  if (sizeof(belief.covariance) != 9 * sizeof(double)) {
    puts("belief covariance");
    ++failures;
  }
  if (MCB_OK != 0 || MCB_ERROR != 1) {
    puts("status values");
    ++failures;
  }
  if (def.name[0] != 'x') ++failures;
  if (failures == 0) puts("c_header_test: ok");
  return failures == 0 ? 0 : 1;
}
