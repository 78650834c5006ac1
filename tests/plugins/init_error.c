/* A plugin whose entry point fails with a message. */
#include <string.h>

#include "mcbench/estimator_plugin.h"

MCB_PLUGIN_ENTRY(host, registrar, abi, err) {
  (void)host;
  (void)registrar;
  *abi = MCB_PLUGIN_ABI_VERSION;
  strcpy(err->message, "no licence for this host");
  return MCB_ERROR;
}
