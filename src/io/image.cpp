#include "io/image.h"

#include "core/error.h"

namespace phasespace::io {

Image::Image(int width, int height, Rgba8 fill) : width_(width), height_(height) {
    if (width < 0 || height < 0) {
        throw InvalidInput("image size " + std::to_string(width) + " x " + std::to_string(height) +
                           " is negative");
    }
    pixels_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
    for (std::size_t i = 0; i < pixels_.size(); i += 4) {
        pixels_[i] = fill.r, pixels_[i + 1] = fill.g, pixels_[i + 2] = fill.b,
        pixels_[i + 3] = fill.a;
    }
}

}  // namespace phasespace::io
