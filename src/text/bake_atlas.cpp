// phasespace_bake_atlas FONT OUTPUT: the build-time generator of the font atlas blob.
// Bakes FONT's SDF atlas with the same code and parameters as a run-time bake (Font::Impl::build)
// and writes the atlas, every glyph's metrics and atlas rectangle, and a header naming the font
// (size, CRC-32) and the bake parameters, to OUTPUT (layout in font_impl.h). The build embeds
// the blob of assets/fonts/DejaVuSans.ttf; Font::load_default() reads it instead of baking.
// Exit 0 on success, 1 on an unreadable font or unwritable output (one line on stderr), 2 for
// bad usage.

#include <cstddef>
#include <exception>
#include <fstream>
#include <iostream>
#include <iterator>
#include <span>
#include <vector>

#include "core/error.h"
#include "io/atomic_file.h"
#include "text/font_impl.h"

int main(int argc, char** argv) {
    using namespace phasespace;
    if (argc != 3) {
        std::cerr << "usage: phasespace_bake_atlas FONT.ttf OUTPUT.atlas\n";
        return 2;
    }
    try {
        std::ifstream in(argv[1], std::ios::binary);
        if (!in) throw Error(std::string("cannot read font '") + argv[1] + "'");
        const std::vector<unsigned char> font(std::istreambuf_iterator<char>(in),
                                              std::istreambuf_iterator<char>{});
        text::Font::Impl impl;
        impl.build(font.data(), argv[1]);
        const std::vector<std::uint8_t> blob = text::detail::write_atlas_blob(impl, font);
        // The generator checks its own output the way the run time will read it.
        text::Font::Impl check;
        if (const std::string why = text::detail::read_atlas_blob(check, blob, font);
            !why.empty()) {
            throw Error("the blob just baked does not read back: " + why);
        }
        io::write_file_atomic(argv[2], std::as_bytes(std::span(blob)));
    } catch (const std::exception& e) {
        std::cerr << "phasespace_bake_atlas: error: " << e.what() << '\n';
        return 1;
    }
    return 0;
}
