#pragma once
// Frames for a video encoder: RGBA to planar YUV 4:2:0 (ffmpeg's yuv420p), BT.709, limited range.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/image.h"

namespace phasespace::animation {

/// BT.709's luma weights of R, G and B (ITU-R BT.709-6, item 3.2).
inline constexpr double kLumaRed = 0.2126, kLumaBlue = 0.0722, kLumaGreen = 1 - 0.2126 - 0.0722;

/// `frame` as yuv420p in `out` (resized): a W x H plane of Y, then W/2 x H/2 planes of Cb and
/// Cr, W and H the frame's size rounded up to even; the padding is black (as ffmpeg's pad
/// filter). The frame's 8-bit values are taken as the coded R'G'B' (sRGB, gamma-encoded, alpha
/// ignored); Y = 16 + 219 E'y and Cb, Cr = 128 + 224 E'cb, E'cr (BT.709 limited range), each
/// rounded from 16.16 fixed point (within 0.51 of the exact value). A chroma sample is that of
/// the mean of its 2 x 2 pixels (centred between them). Integer arithmetic: the same bytes on
/// every machine.
void rgba_to_yuv420(const io::Image& frame, std::vector<std::uint8_t>& out);

/// The bytes of a W x H frame as yuv420p (rgba_to_yuv420's layout).
std::size_t yuv420_size(int width, int height);

/// As rgba_to_yuv420, converting only the samples of pixels [x0, x1) x [y0, y1) (widened to
/// whole 2 x 2 blocks, with the padding next to them) into `out`, which holds a conversion of
/// a frame of this size: the rest keeps its bytes. Converting the rectangles where a frame
/// differs from the one `out` was converted from gives rgba_to_yuv420's bytes of the frame.
void rgba_to_yuv420_rect(const io::Image& frame, std::vector<std::uint8_t>& out, int x0, int y0,
                         int x1, int y1);

}  // namespace phasespace::animation
