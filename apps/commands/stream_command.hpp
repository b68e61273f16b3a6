#pragma once
// `marmot stream` (stream_command.cpp): addStreamCommand() is declared in commands.hpp.
#include "commands/commands.hpp"
