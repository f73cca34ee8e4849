// JPEG and WebP inputs (io/image_file.h): the pixels Pillow decodes from the same files.
#include "io/image_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "io/png.h"

namespace phasespace::io {
namespace {

const std::string kDir = std::string(PHASESPACE_SOURCE_DIR) + "/tests/io/jpeg_webp/";

TEST(ImageFile, JpegAndWebpDecodeToPillowsPixels) {
    // files and references from tests/io/jpeg_webp_reference.py (Pillow over libjpeg-turbo 2.1
    // and libwebp 1.2)
    for (const char* name : {"rgb-420.jpg", "rgb-444-progressive.jpg", "grey.jpg",
                             "lossless-alpha.webp", "lossy.webp"}) {
        const Image got = read_image(kDir + name);
        const Image want = read_png(kDir + name + ".png");
        ASSERT_EQ(got.width(), want.width()) << name;
        ASSERT_EQ(got.height(), want.height()) << name;
        int worst = 0;
        for (std::size_t i = 0; i < got.bytes().size(); ++i) {
            worst = std::max(worst, std::abs(int(got.bytes()[i]) - int(want.bytes()[i])));
        }
        EXPECT_EQ(worst, 0) << name;
    }
}

TEST(ImageFile, TheFormatComesFromTheFirstBytesNotTheName) {
    const std::string dir = std::string(PHASESPACE_BINARY_DIR) + "/test-scratch/image-file/";
    std::filesystem::create_directories(dir);
    std::filesystem::copy_file(kDir + "rgb-420.jpg", dir + "really-a-jpeg.png",
                               std::filesystem::copy_options::overwrite_existing);
    EXPECT_EQ(read_image(dir + "really-a-jpeg.png").width(), 37);
    // a PNG still reads as before
    EXPECT_EQ(read_image(kDir + "grey.jpg.png").width(), 37);
}

TEST(ImageFile, BrokenFilesAreUnreadableImagesNamingTheFile) {
    const std::string dir = std::string(PHASESPACE_BINARY_DIR) + "/test-scratch/image-file/";
    std::filesystem::create_directories(dir);
    const auto expect_unreadable = [](const std::string& path, const std::string& text) {
        try {
            (void)read_image(path);
            ADD_FAILURE() << "no error for " << path;
        } catch (const UnreadableImage& e) {
            EXPECT_EQ(e.exit_code(), 3);
            EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
        }
    };
    std::ofstream(dir + "text.bin") << "hello, not an image";
    expect_unreadable(dir + "text.bin",
                      "not a PNG file (no PNG signature); nor a JPEG or WebP image");
    expect_unreadable(dir + "missing.jpg", "");
    for (const char* name : {"rgb-420.jpg", "lossy.webp"}) {
        std::ifstream in(kDir + name, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), {});
        const std::string cut = dir + "cut-" + name;
        std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
        expect_unreadable(cut, "");
    }
    EXPECT_EQ(sniff_image_format({}), ImageFormat::unknown);
}

}  // namespace
}  // namespace phasespace::io
