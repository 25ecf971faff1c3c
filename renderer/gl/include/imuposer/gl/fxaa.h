// Fast approximate anti-aliasing as a CPU post-process on a read-back image. On llvmpipe a
// full-screen FXAA pass costs more than the whole scene; the same filter on the CPU costs a few ms.
#pragma once
#include "imuposer/core/image.h"

namespace imuposer {

// Smooths edges in place: pixels whose 4-neighbour luma contrast (alpha included) exceeds a
// threshold are blended with their neighbours along the edge. RGB or RGBA; deterministic.
void fxaa(Image& image);

}  // namespace imuposer
