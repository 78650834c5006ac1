#include "commands.h"
namespace mcb::cli { int RunCommand(int, char**, int) { return 1; } }
