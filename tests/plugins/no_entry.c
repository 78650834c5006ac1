/* A shared library that is not a plugin: it does not export mcbench_plugin_init. */
#include "mcbench/estimator_plugin.h"

MCB_PLUGIN_EXPORT int not_the_entry_point(void) { return 42; }
