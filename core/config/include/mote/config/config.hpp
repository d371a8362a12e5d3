// Umbrella header for mote_config: key schema, scene loading, command line.
#pragma once

#include "mote/config/cli.hpp"
#include "mote/config/scene.hpp"
#include "mote/config/schema.hpp"
