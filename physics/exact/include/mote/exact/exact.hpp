// Umbrella header for mote::exact: exact Riemann solutions (Toro 2009 ch. 4), linear sound
// waves, the Sedov-Taylor blast (Kamm & Timmes 2007) and error-norm helpers.
#pragma once

#include "mote/exact/norms.hpp"
#include "mote/exact/riemann.hpp"
#include "mote/exact/sedov.hpp"
#include "mote/exact/soundwave.hpp"
#include "mote/exact/state.hpp"
