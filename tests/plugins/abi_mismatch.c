/* A plugin built for another ABI version (99). */
#include "mcbench/estimator_plugin.h"

MCB_PLUGIN_ENTRY(host, registrar, abi, err) {
  (void)host;
  (void)registrar;
  (void)err;
  *abi = 99u;
  return MCB_OK;
}
