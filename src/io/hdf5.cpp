#include "io/hdf5.h"

#include <hdf5.h>
#include <unistd.h>

#include "io/hdf5_library.h"

#include <algorithm>
#include <memory>
#include <system_error>
#include <utility>

#include "core/check.h"
#include "core/error.h"

namespace phasespace::io {
namespace {

/// Chunks of at most 64 springs x 4096 samples (2 MiB of doubles).
constexpr hsize_t kChunkSprings = 64, kChunkSamples = 4096;

/// HDF5 prints its error stack to stderr unless told not to; our errors are one line.
void silence_hdf5() {
    static const bool silenced = [] {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        return true;
    }();
    (void)silenced;
}

/// An hid_t closed by `Close{}(id)` on destruction.
template <class Close>
struct Id {
    hid_t id = -1;
    Id() = default;
    explicit Id(hid_t i) : id(i) {}
    ~Id() { reset(); }
    Id(const Id&) = delete;
    Id& operator=(const Id&) = delete;
    Id(Id&& o) noexcept : id(o.id) { o.id = -1; }
    Id& operator=(Id&& o) noexcept {
        std::swap(id, o.id);
        return *this;
    }
    void reset() {
        if (id >= 0) Close{}(id);
        id = -1;
    }
    operator hid_t() const { return id; }
};
#define PHASESPACE_HDF5_CLOSER(Name, close)          \
    struct Name {                                    \
        void operator()(hid_t i) const { close(i); } \
    };
PHASESPACE_HDF5_CLOSER(ClosePlist, H5Pclose)
PHASESPACE_HDF5_CLOSER(CloseSpace, H5Sclose)
PHASESPACE_HDF5_CLOSER(CloseType, H5Tclose)
PHASESPACE_HDF5_CLOSER(CloseAttr, H5Aclose)
PHASESPACE_HDF5_CLOSER(CloseDataset, H5Dclose)
PHASESPACE_HDF5_CLOSER(CloseFile, H5Fclose)
#undef PHASESPACE_HDF5_CLOSER
using Prop = Id<ClosePlist>;
using Space = Id<CloseSpace>;
using Type = Id<CloseType>;
using Attr = Id<CloseAttr>;
using Dataset = Id<CloseDataset>;
using File = Id<CloseFile>;

/// A UTF-8 variable-length string type.
Type string_type() {
    Type t(H5Tcopy(H5T_C_S1));
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    return t;
}

}  // namespace

std::size_t sample_file_block_springs(std::size_t samples) {
    // about 4 MiB of doubles per column and block, whole chunks of springs
    const std::size_t fit = (std::size_t{1} << 19) / std::max<std::size_t>(samples, 1);
    return std::max<std::size_t>(kChunkSprings, fit / kChunkSprings * kChunkSprings);
}

struct Hdf5SampleWriter::Handles {
    File file;
    Dataset q, v, energy;
};

namespace {

/// Throws WriteError for a failed HDF5 call (a negative result).
template <class T>
T written(T result, const std::filesystem::path& file, const char* what) {
    if (result < 0) {
        throw WriteError(std::string("cannot write '") + file.string() + "': HDF5 " + what +
                         " failed");
    }
    return result;
}

/// A chunked dataset (shuffle + deflate) of `type` and shape `dims`; no timestamps.
Dataset make_dataset(hid_t file, const char* name, hid_t type, const std::vector<hsize_t>& dims,
                     const std::vector<hsize_t>& chunk, const std::filesystem::path& path) {
    Space space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
    Prop dcpl(H5Pcreate(H5P_DATASET_CREATE));
    written(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), path, "chunk");
    written(H5Pset_shuffle(dcpl), path, "shuffle filter");
    written(H5Pset_deflate(dcpl, 1), path, "deflate filter");
    written(H5Pset_obj_track_times(dcpl, 0), path, "dataset properties");
    written(H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER), path, "dataset properties");
    return Dataset(
        written(H5Dcreate2(file, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), path, name));
}

/// Writes a whole 1-D dataset of n values.
template <class T>
void write_column(hid_t file, const char* name, hid_t file_type, hid_t mem_type,
                  const std::vector<T>& values, const std::filesystem::path& path) {
    const hsize_t n = values.size();
    Dataset d = make_dataset(file, name, file_type, {n}, {std::min<hsize_t>(n, 1 << 16)}, path);
    written(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), path, name);
}

void write_string_attribute(hid_t file, const char* name, const std::vector<std::string>& values,
                            bool scalar, const std::filesystem::path& path) {
    Type type = string_type();
    const hsize_t n = values.size();
    Space space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr));
    Attr a(written(H5Acreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT), path, name));
    std::vector<const char*> ptrs;
    for (const std::string& s : values) ptrs.push_back(s.c_str());
    written(H5Awrite(a, type, ptrs.data()), path, name);
}

template <class T>
void write_attribute(hid_t file, const char* name, hid_t file_type, hid_t mem_type,
                     const std::vector<T>& values, bool scalar, const std::filesystem::path& path) {
    const hsize_t n = values.size();
    Space space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr));
    Attr a(written(H5Acreate2(file, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT), path, name));
    written(H5Awrite(a, mem_type, values.data()), path, name);
}

}  // namespace

Hdf5SampleWriter::Hdf5SampleWriter(std::filesystem::path destination,
                                   const SampleFileLayout& layout, const SpringColumns& springs)
    : destination_(std::move(destination)), layout_(layout), h_(new Handles) {
    silence_hdf5();
    PHASESPACE_CHECK(layout.runs() > 0 && layout.samples() > 0 && layout.springs > 0);
    PHASESPACE_CHECK(springs.spring.size() == layout.springs);
    const std::filesystem::path& path = destination_;
    std::error_code ec;
    const std::filesystem::path folder =
        path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    std::filesystem::create_directories(folder, ec);
    temporary_ = folder / (std::string(".") + path.filename().string() + ".tmp-" +
                           std::to_string(::getpid()));
    Prop fcpl(H5Pcreate(H5P_FILE_CREATE));
    written(H5Pset_obj_track_times(fcpl, 0), path, "file properties");
    Prop fapl(H5Pcreate(H5P_FILE_ACCESS));
    written(H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_V110), path, "file properties");
    h_->file = File(H5Fcreate(temporary_.c_str(), H5F_ACC_TRUNC, fcpl, fapl));
    if (h_->file < 0) {
        delete h_;
        h_ = nullptr;
        throw WriteError(std::string("cannot write '") + path.string() + "': HDF5 cannot create '" +
                         temporary_.string() + "'");
    }
    const hid_t f = h_->file;
    write_string_attribute(f, "format", {"phasespace simulate samples 1"}, true, path);
    write_string_attribute(f, "phasespace_version", {PHASESPACE_VERSION}, true, path);
    write_string_attribute(f, "scheme", layout.schemes, false, path);
    write_attribute(f, "dt", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, layout.dt, false, path);
    write_attribute(f, "steps", H5T_STD_I64LE, H5T_NATIVE_INT64, std::vector{layout.steps}, true,
                    path);
    write_attribute(f, "every", H5T_STD_I64LE, H5T_NATIVE_INT64, std::vector{layout.every}, true,
                    path);
    const hsize_t runs = layout.runs(), n = layout.springs, samples = layout.samples();
    const std::vector<hsize_t> dims{runs, n, samples},
        chunk{1, std::min(n, kChunkSprings), std::min(samples, kChunkSamples)};
    h_->q = make_dataset(f, "q", H5T_IEEE_F64LE, dims, chunk, path);
    h_->v = make_dataset(f, "v", H5T_IEEE_F64LE, dims, chunk, path);
    h_->energy = make_dataset(f, "energy", H5T_IEEE_F64LE, dims, chunk, path);
    std::vector<double> t;
    t.reserve(runs * samples);
    for (std::size_t r = 0; r < runs; ++r)
        for (const std::int64_t s : layout.sample_steps)
            t.push_back(static_cast<double>(s) * layout.dt[r]);
    {
        Dataset td = make_dataset(f, "t", H5T_IEEE_F64LE, {runs, samples},
                                  {1, std::min(samples, kChunkSamples)}, path);
        written(H5Dwrite(td, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data()), path,
                "t");
    }
    write_column(f, "step", H5T_STD_I64LE, H5T_NATIVE_INT64, layout.sample_steps, path);
    write_column(f, "spring", H5T_STD_I64LE, H5T_NATIVE_INT64, springs.spring, path);
    write_column(f, "m", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, springs.m, path);
    write_column(f, "k", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, springs.k, path);
    write_column(f, "c", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, springs.c, path);
}

Hdf5SampleWriter::~Hdf5SampleWriter() {
    if (h_ == nullptr) return;
    delete h_;
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
}

void Hdf5SampleWriter::write_block(std::size_t run, std::size_t first, std::size_t count,
                                   const double* q, const double* v, const double* energy) {
    PHASESPACE_CHECK(h_ != nullptr && run < layout_.runs() && first + count <= layout_.springs);
    const hsize_t start[3] = {run, first, 0}, size[3] = {1, count, layout_.samples()};
    const hsize_t values = count * layout_.samples();
    Space memory(H5Screate_simple(1, &values, nullptr));
    const std::pair<const Dataset*, const double*> columns[] = {
        {&h_->q, q}, {&h_->v, v}, {&h_->energy, energy}};
    for (auto [dataset, data] : columns) {
        Space file_space(H5Dget_space(*dataset));
        written(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, size, nullptr),
                destination_, "hyperslab");
        written(H5Dwrite(*dataset, H5T_NATIVE_DOUBLE, memory, file_space, H5P_DEFAULT, data),
                destination_, "write");
    }
}

void Hdf5SampleWriter::commit() {
    PHASESPACE_CHECK(h_ != nullptr);
    h_->q.reset();
    h_->v.reset();
    h_->energy.reset();
    const herr_t closed = H5Fclose(h_->file.id);
    h_->file.id = -1;
    written(closed, destination_, "close");
    std::error_code ec;
    std::filesystem::rename(temporary_, destination_, ec);
    if (ec) {
        throw WriteError(std::string("cannot write '") + destination_.string() +
                         "': " + ec.message());
    }
    delete h_;
    h_ = nullptr;
}

struct Hdf5SampleReader::Handles {
    File file;
    Dataset q, v, energy;
};

namespace {

template <class T>
T read_ok(T result, const std::filesystem::path& file, const char* what) {
    if (result < 0) {
        throw ReadError(std::string("'") + file.string() +
                        "': not an HDF5 file of phasespace simulate (" + what + ")");
    }
    return result;
}

/// The number of elements of an attribute or dataset's space.
hsize_t element_count(hid_t space) {
    return static_cast<hsize_t>(H5Sget_simple_extent_npoints(space));
}

template <class T>
std::vector<T> read_attribute(hid_t file, const char* name, hid_t mem_type,
                              const std::filesystem::path& path) {
    Attr a(read_ok(H5Aopen(file, name, H5P_DEFAULT), path, name));
    Space s(H5Aget_space(a));
    std::vector<T> out(element_count(s));
    read_ok(H5Aread(a, mem_type, out.data()), path, name);
    return out;
}

std::vector<std::string> read_strings(hid_t file, const char* name,
                                      const std::filesystem::path& path) {
    Attr a(read_ok(H5Aopen(file, name, H5P_DEFAULT), path, name));
    Space s(H5Aget_space(a));
    Type type = string_type();
    std::vector<char*> ptrs(element_count(s), nullptr);
    read_ok(H5Aread(a, type, ptrs.data()), path, name);
    std::vector<std::string> out;
    for (char* p : ptrs) out.emplace_back(p != nullptr ? p : "");
    H5Dvlen_reclaim(type, s, H5P_DEFAULT, ptrs.data());
    return out;
}

template <class T>
std::vector<T> read_column(hid_t file, const char* name, hid_t mem_type,
                           const std::filesystem::path& path) {
    Dataset d(read_ok(H5Dopen2(file, name, H5P_DEFAULT), path, name));
    Space s(H5Dget_space(d));
    std::vector<T> out(element_count(s));
    read_ok(H5Dread(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), path, name);
    return out;
}

}  // namespace

Hdf5SampleReader::Hdf5SampleReader(const std::filesystem::path& file)
    : file_(file), h_(new Handles) {
    silence_hdf5();
    std::unique_ptr<Handles> owned(h_);
    h_->file = File(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    if (h_->file < 0)
        throw ReadError(std::string("'") + file.string() + "': cannot be read as an HDF5 file");
    const hid_t f = h_->file;
    const std::vector<std::string> format = read_strings(f, "format", file);
    if (format.size() != 1 || format[0] != "phasespace simulate samples 1")
        throw ReadError(std::string("'") + file.string() +
                        "': not an HDF5 file of phasespace simulate");
    layout_.schemes = read_strings(f, "scheme", file);
    layout_.dt = read_attribute<double>(f, "dt", H5T_NATIVE_DOUBLE, file);
    layout_.steps = read_attribute<std::int64_t>(f, "steps", H5T_NATIVE_INT64, file).at(0);
    layout_.every = read_attribute<std::int64_t>(f, "every", H5T_NATIVE_INT64, file).at(0);
    layout_.sample_steps = read_column<std::int64_t>(f, "step", H5T_NATIVE_INT64, file);
    springs_.spring = read_column<std::int64_t>(f, "spring", H5T_NATIVE_INT64, file);
    springs_.m = read_column<double>(f, "m", H5T_NATIVE_DOUBLE, file);
    springs_.k = read_column<double>(f, "k", H5T_NATIVE_DOUBLE, file);
    springs_.c = read_column<double>(f, "c", H5T_NATIVE_DOUBLE, file);
    layout_.springs = springs_.spring.size();
    h_->q = Dataset(read_ok(H5Dopen2(f, "q", H5P_DEFAULT), file, "q"));
    h_->v = Dataset(read_ok(H5Dopen2(f, "v", H5P_DEFAULT), file, "v"));
    h_->energy = Dataset(read_ok(H5Dopen2(f, "energy", H5P_DEFAULT), file, "energy"));
    for (const hid_t d : {hid_t(h_->q), hid_t(h_->v), hid_t(h_->energy)}) {
        Space s(H5Dget_space(d));
        hsize_t dims[3] = {0, 0, 0};
        if (H5Sget_simple_extent_ndims(s) != 3 ||
            H5Sget_simple_extent_dims(s, dims, nullptr) != 3 || dims[0] != layout_.runs() ||
            dims[1] != layout_.springs || dims[2] != layout_.samples() ||
            layout_.dt.size() != layout_.runs())
            throw ReadError(std::string("'") + file.string() +
                            "': datasets of inconsistent shapes");
    }
    owned.release();
}

Hdf5SampleReader::~Hdf5SampleReader() { delete h_; }

void Hdf5SampleReader::read_block(std::size_t run, std::size_t first, std::size_t count, double* q,
                                  double* v, double* energy) const {
    PHASESPACE_CHECK(run < layout_.runs() && first + count <= layout_.springs);
    const hsize_t start[3] = {run, first, 0}, size[3] = {1, count, layout_.samples()};
    const hsize_t values = count * layout_.samples();
    Space memory(H5Screate_simple(1, &values, nullptr));
    const std::pair<const Dataset*, double*> columns[] = {
        {&h_->q, q}, {&h_->v, v}, {&h_->energy, energy}};
    for (auto [dataset, data] : columns) {
        Space file_space(H5Dget_space(*dataset));
        read_ok(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, size, nullptr),
                file_, "hyperslab");
        read_ok(H5Dread(*dataset, H5T_NATIVE_DOUBLE, memory, file_space, H5P_DEFAULT, data), file_,
                "read");
    }
}

}  // namespace phasespace::io
