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
  hdf5_library.cpp
  image.cpp
  image_file.cpp
  npy.cpp
  png.cpp
  run_deflate.cpp
  temp_dir.cpp
  video_read.cpp
)
phasespace_include_root(phasespace_io io)
target_link_libraries(phasespace_io PUBLIC phasespace_core PRIVATE PkgConfig::LIBDEFLATE
                      PkgConfig::SPNG PkgConfig::TURBOJPEG PkgConfig::WEBP
                      PUBLIC PkgConfig::GIFLIB)
# HDF5 is loaded when a command first reads or writes an HDF5 file (io/hdf5_library.h), by the
# soname of the library found here: its headers and definitions, not its link line.
set(phasespace_hdf5_library "")
foreach(lib IN LISTS HDF5_C_LIBRARIES)
  if(lib MATCHES "hdf5[^/]*\\.so" AND NOT phasespace_hdf5_library)
    set(phasespace_hdf5_library "${lib}")
  endif()
endforeach()
if(NOT phasespace_hdf5_library)
  message(FATAL_ERROR "no shared HDF5 C library among HDF5_C_LIBRARIES: ${HDF5_C_LIBRARIES}")
endif()
execute_process(COMMAND objdump -p "${phasespace_hdf5_library}" OUTPUT_VARIABLE hdf5_dynamic
                RESULT_VARIABLE hdf5_objdump)
string(REGEX MATCH "SONAME +([^\n ]+)" hdf5_soname_line "${hdf5_dynamic}")
if(NOT hdf5_objdump EQUAL 0 OR NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "cannot read the soname of ${phasespace_hdf5_library} (objdump -p)")
endif()
set_source_files_properties(hdf5_library.cpp PROPERTIES
  COMPILE_DEFINITIONS "PHASESPACE_HDF5_SONAME=\"${CMAKE_MATCH_1}\"")
target_include_directories(phasespace_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(phasespace_io PRIVATE ${HDF5_DEFINITIONS})
