// Compiled only by the test UpwardIncludeDoesNotCompile, linked against phasespace_sim: the sim
// layer does not see the plot layer's headers, so this include must fail.
#include "plot/figure.h"
