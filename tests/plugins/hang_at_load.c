/* A plugin whose entry point never returns: loading it must be an error naming it after a
 * deadline, not a process that hangs at start (server/serve/plugin_probe.h). */
#include <unistd.h>

#include "mcbench/estimator_plugin.h"

MCB_PLUGIN_ENTRY(host, registrar, abi, err) {
  (void)host;
  (void)registrar;
  (void)err;
  *abi = MCB_PLUGIN_ABI_VERSION;
  for (;;) pause();
  return MCB_OK;
}
