/* A plugin whose entry point crashes (a write through a null pointer): loading it must be an
 * error naming it, not the end of the process that loads it (server/serve/plugin_probe.h). */
#include <stddef.h>

#include "mcbench/estimator_plugin.h"

MCB_PLUGIN_ENTRY(host, registrar, abi, err) {
  volatile int* nowhere = NULL;
  (void)host;
  (void)registrar;
  (void)err;
  *abi = MCB_PLUGIN_ABI_VERSION;
  *nowhere = 1;
  return MCB_OK;
}
