#include "commands.h"
namespace mcb::cli { int ScenariosCommand(int, char**, int) { return 1; } }
