find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(GIFLIB REQUIRED IMPORTED_TARGET libgif)
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)  # Debian: libspng-dev
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)  # Debian: libturbojpeg0-dev
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp)  # Debian: libwebp-dev
find_package(HDF5 REQUIRED COMPONENTS C)  # Debian: libhdf5-dev (simulate --format hdf5)

add_library(phasespace_io STATIC
  atomic_file.cpp
  gif.cpp
  gif_read.cpp
  hdf5.cpp
  image.cpp
  image_file.cpp
  npy.cpp
  png.cpp
  run_deflate.cpp
  video_read.cpp
)
phasespace_include_root(phasespace_io io)
target_link_libraries(phasespace_io PUBLIC phasespace_core PRIVATE PkgConfig::LIBDEFLATE
                      PkgConfig::SPNG PkgConfig::TURBOJPEG PkgConfig::WEBP HDF5::HDF5
                      PUBLIC PkgConfig::GIFLIB)
