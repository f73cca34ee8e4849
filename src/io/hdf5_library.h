#pragma once
// Internal to io/hdf5.cpp: libhdf5 loaded when a command first reads or writes an HDF5 file
// (dlopen), not linked. Linking it made every process load HDF5 and what Debian's build of it
// links (libcurl, GnuTLS, Kerberos, LDAP, SSH: 34 more libraries), about 14 ms of CPU per
// process measured here, for the one command in a hundred that writes HDF5.
//
// Include after <hdf5.h>: the macros below turn the library's functions and the globals behind
// its type and property-list macros (H5T_NATIVE_DOUBLE is `(H5open(), H5T_NATIVE_DOUBLE_g)`)
// into the loaded library's, so that hdf5.cpp reads as plain HDF5 code.

#include <hdf5.h>

#define PHASESPACE_HDF5_FUNCTIONS(X)                                                             \
    X(H5open)                                                                                    \
    X(H5check_version) X(H5Eset_auto2) X(H5Fcreate) X(H5Fopen) X(H5Fclose) X(H5Pcreate)          \
        X(H5Pclose) X(H5Pset_obj_track_times) X(H5Pset_libver_bounds) X(H5Pset_chunk)            \
            X(H5Pset_shuffle) X(H5Pset_deflate) X(H5Pset_fill_time) X(H5Screate)                 \
                X(H5Screate_simple) X(H5Sclose) X(H5Sselect_hyperslab)                           \
                    X(H5Sget_simple_extent_ndims) X(H5Sget_simple_extent_dims)                   \
                        X(H5Sget_simple_extent_npoints) X(H5Tcopy) X(H5Tset_size) X(H5Tset_cset) \
                            X(H5Tclose) X(H5Dcreate2) X(H5Dopen2) X(H5Dclose) X(H5Dwrite)        \
                                X(H5Dread) X(H5Dget_space) X(H5Dvlen_reclaim) X(H5Acreate2)      \
                                    X(H5Aopen) X(H5Aclose) X(H5Awrite) X(H5Aread) X(H5Aget_space)

#define PHASESPACE_HDF5_GLOBALS(X)                                             \
    X(H5T_NATIVE_DOUBLE_g)                                                     \
    X(H5T_NATIVE_INT64_g) X(H5T_IEEE_F64LE_g) X(H5T_STD_I64LE_g) X(H5T_C_S1_g) \
        X(H5P_CLS_FILE_CREATE_ID_g) X(H5P_CLS_FILE_ACCESS_ID_g) X(H5P_CLS_DATASET_CREATE_ID_g)

namespace phasespace::io::hdf5 {

/// The functions (with the header's own signatures) and the global ids of the loaded library.
struct Library {
#define PHASESPACE_HDF5_MEMBER(name) decltype(&::name) name = nullptr;
    PHASESPACE_HDF5_FUNCTIONS(PHASESPACE_HDF5_MEMBER)
#undef PHASESPACE_HDF5_MEMBER
#define PHASESPACE_HDF5_MEMBER(name) hid_t name = -1;
    PHASESPACE_HDF5_GLOBALS(PHASESPACE_HDF5_MEMBER)
#undef PHASESPACE_HDF5_MEMBER
};

/// The library, loaded (by its soname, PHASESPACE_HDF5_SONAME) and initialised on the first
/// call, with its version checked against the header's as a linked program's first call does;
/// throws Error naming the library and the loader's reason where it cannot be loaded.
const Library& library();

}  // namespace phasespace::io::hdf5

// From here on, HDF5's names are the loaded library's (but in the loader itself, which names
// the real symbols).
#ifndef PHASESPACE_HDF5_LOADER
#undef H5OPEN
#define H5OPEN
#undef H5CHECK
#define H5CHECK
#define PHASESPACE_HDF5_REDIRECT(name) (::phasespace::io::hdf5::library().name)
#define H5open PHASESPACE_HDF5_REDIRECT(H5open)
#define H5Eset_auto2 PHASESPACE_HDF5_REDIRECT(H5Eset_auto2)
#define H5Fcreate PHASESPACE_HDF5_REDIRECT(H5Fcreate)
#define H5Fopen PHASESPACE_HDF5_REDIRECT(H5Fopen)
#define H5Fclose PHASESPACE_HDF5_REDIRECT(H5Fclose)
#define H5Pcreate PHASESPACE_HDF5_REDIRECT(H5Pcreate)
#define H5Pclose PHASESPACE_HDF5_REDIRECT(H5Pclose)
#define H5Pset_obj_track_times PHASESPACE_HDF5_REDIRECT(H5Pset_obj_track_times)
#define H5Pset_libver_bounds PHASESPACE_HDF5_REDIRECT(H5Pset_libver_bounds)
#define H5Pset_chunk PHASESPACE_HDF5_REDIRECT(H5Pset_chunk)
#define H5Pset_shuffle PHASESPACE_HDF5_REDIRECT(H5Pset_shuffle)
#define H5Pset_deflate PHASESPACE_HDF5_REDIRECT(H5Pset_deflate)
#define H5Pset_fill_time PHASESPACE_HDF5_REDIRECT(H5Pset_fill_time)
#define H5Screate PHASESPACE_HDF5_REDIRECT(H5Screate)
#define H5Screate_simple PHASESPACE_HDF5_REDIRECT(H5Screate_simple)
#define H5Sclose PHASESPACE_HDF5_REDIRECT(H5Sclose)
#define H5Sselect_hyperslab PHASESPACE_HDF5_REDIRECT(H5Sselect_hyperslab)
#define H5Sget_simple_extent_ndims PHASESPACE_HDF5_REDIRECT(H5Sget_simple_extent_ndims)
#define H5Sget_simple_extent_dims PHASESPACE_HDF5_REDIRECT(H5Sget_simple_extent_dims)
#define H5Sget_simple_extent_npoints PHASESPACE_HDF5_REDIRECT(H5Sget_simple_extent_npoints)
#define H5Tcopy PHASESPACE_HDF5_REDIRECT(H5Tcopy)
#define H5Tset_size PHASESPACE_HDF5_REDIRECT(H5Tset_size)
#define H5Tset_cset PHASESPACE_HDF5_REDIRECT(H5Tset_cset)
#define H5Tclose PHASESPACE_HDF5_REDIRECT(H5Tclose)
#define H5Dcreate2 PHASESPACE_HDF5_REDIRECT(H5Dcreate2)
#define H5Dopen2 PHASESPACE_HDF5_REDIRECT(H5Dopen2)
#define H5Dclose PHASESPACE_HDF5_REDIRECT(H5Dclose)
#define H5Dwrite PHASESPACE_HDF5_REDIRECT(H5Dwrite)
#define H5Dread PHASESPACE_HDF5_REDIRECT(H5Dread)
#define H5Dget_space PHASESPACE_HDF5_REDIRECT(H5Dget_space)
#define H5Dvlen_reclaim PHASESPACE_HDF5_REDIRECT(H5Dvlen_reclaim)
#define H5Acreate2 PHASESPACE_HDF5_REDIRECT(H5Acreate2)
#define H5Aopen PHASESPACE_HDF5_REDIRECT(H5Aopen)
#define H5Aclose PHASESPACE_HDF5_REDIRECT(H5Aclose)
#define H5Awrite PHASESPACE_HDF5_REDIRECT(H5Awrite)
#define H5Aread PHASESPACE_HDF5_REDIRECT(H5Aread)
#define H5Aget_space PHASESPACE_HDF5_REDIRECT(H5Aget_space)
#define H5T_NATIVE_DOUBLE_g PHASESPACE_HDF5_REDIRECT(H5T_NATIVE_DOUBLE_g)
#define H5T_NATIVE_INT64_g PHASESPACE_HDF5_REDIRECT(H5T_NATIVE_INT64_g)
#define H5T_IEEE_F64LE_g PHASESPACE_HDF5_REDIRECT(H5T_IEEE_F64LE_g)
#define H5T_STD_I64LE_g PHASESPACE_HDF5_REDIRECT(H5T_STD_I64LE_g)
#define H5T_C_S1_g PHASESPACE_HDF5_REDIRECT(H5T_C_S1_g)
#define H5P_CLS_FILE_CREATE_ID_g PHASESPACE_HDF5_REDIRECT(H5P_CLS_FILE_CREATE_ID_g)
#define H5P_CLS_FILE_ACCESS_ID_g PHASESPACE_HDF5_REDIRECT(H5P_CLS_FILE_ACCESS_ID_g)
#define H5P_CLS_DATASET_CREATE_ID_g PHASESPACE_HDF5_REDIRECT(H5P_CLS_DATASET_CREATE_ID_g)
#endif  // PHASESPACE_HDF5_LOADER
