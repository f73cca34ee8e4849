// Compiled only by the test DownwardIncludeCompiles, linked against phasespace_sim: a layer sees
// the headers of the layers it links (the control for UpwardIncludeDoesNotCompile).
#include "core/error.h"
#include "sim/registry.h"
