#include "io/image.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <utility>

#include "core/error.h"
#include "core/huge_pages.h"

namespace phasespace::io {

void advise_huge_pages(void* data, std::size_t size) noexcept {
    core::advise_huge_pages(data, size);
}

Image::Image(int width, int height, Uninitialized) : width_(width), height_(height) {
    if (width < 0 || height < 0) {
        throw InvalidInput("image size " + std::to_string(width) + " x " + std::to_string(height) +
                           " is negative");
    }
    pixels_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
}

Image::~Image() = default;

Image::Image(const Image& other) : width_(other.width_), height_(other.height_) {
    pixels_.resize(other.pixels_.size());  // default-initialised: each byte written once
    if (!pixels_.empty()) std::memcpy(pixels_.data(), other.pixels_.data(), pixels_.size());
}

Image& Image::operator=(const Image& other) {
    if (this != &other) *this = Image(other);
    return *this;
}

Image::Image(Image&& other) noexcept = default;

Image& Image::operator=(Image&& other) noexcept = default;

Image Image::from_pixels(int width, int height, PixelBuffer pixels) {
    if (width < 0 || height < 0 ||
        pixels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4) {
        throw InvalidInput("image size " + std::to_string(width) + " x " + std::to_string(height) +
                           " does not match its " + std::to_string(pixels.size()) + " bytes");
    }
    Image image;
    image.width_ = width, image.height_ = height;
    image.pixels_ = std::move(pixels);
    return image;
}

Image::Image(int width, int height, Rgba8 fill) : Image(width, height, uninitialized) {
    for (std::size_t i = 0; i < pixels_.size(); i += 4) {
        pixels_[i] = fill.r, pixels_[i + 1] = fill.g, pixels_[i + 2] = fill.b,
        pixels_[i + 3] = fill.a;
    }
}

}  // namespace phasespace::io
