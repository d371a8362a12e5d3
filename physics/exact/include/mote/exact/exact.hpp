// Umbrella header for mote::exact: exact Riemann solutions (Toro 2009 ch. 4), linear sound
// waves, the Sedov-Taylor blast (Kamm & Timmes 2007), the dust tests (DUSTYBOX, DUSTYWAVE,
// DUSTYSHOCK, DUSTYDIFFUSE; Laibe & Price 2011, 2012; Price & Laibe 2015) and error-norm helpers.
#pragma once

#include "mote/exact/dustybox.hpp"
#include "mote/exact/dustydiffuse.hpp"
#include "mote/exact/dustyshock.hpp"
#include "mote/exact/dustywave.hpp"
#include "mote/exact/norms.hpp"
#include "mote/exact/riemann.hpp"
#include "mote/exact/sedov.hpp"
#include "mote/exact/soundwave.hpp"
#include "mote/exact/state.hpp"
