#include "app/sample_output.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include "analysis/energy.h"
#include "analysis/force_analysis.h"
#include "core/check.h"
#include "core/error.h"
#include "core/format.h"
#include "core/text.h"
#include "io/atomic_file.h"
#include "io/npy.h"

namespace phasespace::app {
namespace {

static_assert(std::endian::native == std::endian::little, "NPY records are written as in memory");

constexpr std::string_view kCsvHeader = "scheme,dt,spring,step,t,q,v,energy\n";

/// The NPY record: one CSV row. The scheme's name is NUL-padded to 32 bytes.
constexpr std::size_t kSchemeBytes = 32;
constexpr std::size_t kRecordBytes = kSchemeBytes + 7 * 8;
/// The bytes of a record that name its run: scheme and dt.
constexpr std::size_t kRunKeyBytes = kSchemeBytes + 8;

const std::vector<io::NpyField>& npy_fields() {
    static const std::vector<io::NpyField> fields{
        {"scheme", "|S32"}, {"dt", "<f8"}, {"spring", "<i8"}, {"step", "<i8"},
        {"t", "<f8"},       {"q", "<f8"},  {"v", "<f8"},      {"energy", "<f8"}};
    return fields;
}

/// The energy of spring `i` of `e` at (q, v), counting an overflow (energy not finite where q
/// and v are); none under a force law that conserves no energy (it depends on v or t).
std::optional<double> counted_energy(const sim::Ensemble& e, std::size_t i, double q, double v,
                                     std::size_t spring, std::int64_t step, EnergyOverflow& o) {
    if (e.general_force()) return analysis::spring_energy(e, i, q, v);
    const double energy = analysis::energy(e.m[i], e.k[i], q, v);
    if (!std::isfinite(energy) && std::isfinite(q) && std::isfinite(v)) {
        if (o.rows++ == 0) o.spring = spring, o.step = step;
    }
    return energy;
}

/// The energy as NPY and HDF5 store it: NaN where the law conserves none.
double stored_energy(const std::optional<double>& e) {
    return e ? *e : std::numeric_limits<double>::quiet_NaN();
}

io::AtomicFile open_output(const std::string& output) {
    return output == "-" ? io::AtomicFile::standard_output() : io::AtomicFile(output);
}

/// What the CSV and NPY sinks share: the output, the spec and a buffer written out in pieces.
class BufferedSink : public SampleSink {
  public:
    BufferedSink(const std::string& output, const SampleFileSpec& spec, std::size_t piece)
        : out_(open_output(output)), spec_(spec), piece_(piece) {
        buf_.reserve(piece);
    }
    void commit() override {
        out_.write(buf_);
        buf_.clear();
        out_.commit();
    }

  protected:
    /// Writes the buffer out once it holds a piece.
    void write_full_piece() {
        if (buf_.size() >= piece_) {
            out_.write(buf_);
            buf_.clear();
        }
    }

    io::AtomicFile out_;
    SampleFileSpec spec_;
    std::string buf_;

  private:
    std::size_t piece_;
};

class CsvSink final : public BufferedSink {
  public:
    CsvSink(const std::string& output, const SampleFileSpec& spec)
        : BufferedSink(output, spec, (1 << 16) - 512) {
        if (spec.header) out_.write(kCsvHeader);
    }
    void write_block(std::size_t run, std::size_t first, const sim::Ensemble& params,
                     const sim::Trajectory& traj, EnergyOverflow& overflow) override {
        char num[32];
        auto field = [&](double x) {
            buf_.append(num, format_number(num, x));
            buf_.push_back(',');
        };
        std::string prefix = spec_.layout.schemes[run];
        prefix.push_back(',');
        prefix.append(num, format_number(num, spec_.layout.dt[run]));
        prefix.push_back(',');
        for (std::size_t i = 0; i < traj.springs(); ++i) {
            const std::size_t spring = spec_.first_spring + first + i;
            const std::string spring_text = std::to_string(spring);
            for (std::size_t s = 0; s < traj.samples(); ++s) {
                buf_ += prefix;
                buf_ += spring_text;
                buf_.push_back(',');
                buf_ += std::to_string(traj.step(s));
                buf_.push_back(',');
                const double q = traj.q(i, s), v = traj.v(i, s);
                field(traj.t(s));
                field(q);
                field(v);
                // empty where the law conserves no energy
                const std::optional<double> e =
                    counted_energy(params, i, q, v, spring, traj.step(s), overflow);
                if (e) buf_.append(num, format_number(num, *e));
                buf_.push_back('\n');
                write_full_piece();
            }
        }
    }
};

class NpySink final : public BufferedSink {
  public:
    NpySink(const std::string& output, const SampleFileSpec& spec)
        : BufferedSink(output, spec, kRecordBytes * 1024) {
        const std::uint64_t records = static_cast<std::uint64_t>(spec.layout.runs()) *
                                      spec.layout.springs * spec.layout.samples();
        out_.write(io::npy_header(npy_fields(), records));
    }
    void write_block(std::size_t run, std::size_t first, const sim::Ensemble& params,
                     const sim::Trajectory& traj, EnergyOverflow& overflow) override {
        char record[kRecordBytes] = {};
        const std::string& name = spec_.layout.schemes[run];
        std::memcpy(record, name.data(), std::min(name.size(), kSchemeBytes));
        std::memcpy(record + kSchemeBytes, &spec_.layout.dt[run], 8);
        for (std::size_t i = 0; i < traj.springs(); ++i) {
            const auto spring = static_cast<std::int64_t>(spec_.first_spring + first + i);
            std::memcpy(record + 40, &spring, 8);
            for (std::size_t s = 0; s < traj.samples(); ++s) {
                const std::int64_t step = traj.step(s);
                const double t = traj.t(s), q = traj.q(i, s), v = traj.v(i, s);
                const double e = stored_energy(counted_energy(
                    params, i, q, v, static_cast<std::size_t>(spring), step, overflow));
                std::memcpy(record + 48, &step, 8);
                std::memcpy(record + 56, &t, 8);
                std::memcpy(record + 64, &q, 8);
                std::memcpy(record + 72, &v, 8);
                std::memcpy(record + 80, &e, 8);
                buf_.append(record, kRecordBytes);
                write_full_piece();
            }
        }
    }
};

io::SpringColumns spring_columns(const sim::Ensemble& springs, std::size_t first) {
    io::SpringColumns c;
    for (std::size_t i = 0; i < springs.size(); ++i)
        c.spring.push_back(static_cast<std::int64_t>(first + i));
    c.m = springs.m;
    c.k = springs.k;
    c.c = springs.c;
    return c;
}

class Hdf5Sink final : public SampleSink {
  public:
    Hdf5Sink(const std::string& output, const SampleFileSpec& spec, const sim::Ensemble& springs)
        : out_(output, spec.layout, spring_columns(springs, spec.first_spring)), spec_(spec) {}
    void write_block(std::size_t run, std::size_t first, const sim::Ensemble& params,
                     const sim::Trajectory& traj, EnergyOverflow& overflow) override {
        const std::size_t n = traj.springs(), samples = traj.samples();
        q_.resize(n * samples);
        v_.resize(n * samples);
        e_.resize(n * samples);
        for (std::size_t s = 0; s < samples; ++s) {
            const double* qr = traj.q_row(s);
            const double* vr = traj.v_row(s);
            for (std::size_t i = 0; i < n; ++i)
                q_[i * samples + s] = qr[i], v_[i * samples + s] = vr[i];
        }
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t s = 0; s < samples; ++s)
                e_[i * samples + s] = stored_energy(
                    counted_energy(params, i, q_[i * samples + s], v_[i * samples + s],
                                   spec_.first_spring + first + i, traj.step(s), overflow));
        out_.write_block(run, first, n, q_.data(), v_.data(), e_.data());
    }
    void commit() override { out_.commit(); }

  private:
    io::Hdf5SampleWriter out_;
    SampleFileSpec spec_;
    std::vector<double> q_, v_, e_;
};

/// A run's records in one shard file: [begin, end) bytes, its run key, first and last spring.
struct Block {
    std::string key;
    std::uint64_t begin = 0, end = 0;
    std::int64_t first_spring = -1, last_spring = -1;
};

/// The CSV blocks of a shard (its header line skipped); whether it had the header.
std::vector<Block> csv_blocks(const std::string& file, bool& header) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw ReadError(std::string("'") + file + "': cannot be read");
    std::vector<Block> blocks;
    std::uint64_t at = 0;
    header = false;
    std::size_t line_no = 0;
    // a row of simulate's CSV is far shorter than this: a longer line is not one (and a file
    // without line breaks is not read to its end first)
    char row[4096];
    while (in.getline(row, sizeof row) || in.gcount() == sizeof row - 1) {
        if (in.fail()) {
            throw ReadError(file + ":" + std::to_string(line_no + 1) +
                            ": not a row of phasespace simulate's CSV (longer than " +
                            std::to_string(sizeof row - 1) + " bytes)");
        }
        const std::string line(row, static_cast<std::size_t>(in.gcount()) - (in.eof() ? 0 : 1));
        const std::uint64_t begin = at;
        at += line.size() + 1;
        ++line_no;
        if (line_no == 1 && line + "\n" == kCsvHeader) {
            header = true;
            continue;
        }
        const std::size_t c1 = line.find(','),
                          c2 = c1 == std::string::npos ? c1 : line.find(',', c1 + 1);
        const std::size_t c3 = c2 == std::string::npos ? c2 : line.find(',', c2 + 1);
        std::int64_t spring = -1;
        if (c3 == std::string::npos ||
            std::from_chars(line.data() + c2 + 1, line.data() + c3, spring).ec != std::errc{})
            throw ReadError(file + ":" + std::to_string(line_no) +
                            ": not a row of phasespace simulate's CSV");
        const std::string key = line.substr(0, c2);
        if (blocks.empty() || blocks.back().key != key) {
            blocks.push_back({key, begin, begin, spring, spring});
        }
        blocks.back().end = at;
        blocks.back().last_spring = spring;
    }
    return blocks;
}

/// The NPY blocks of a shard; its records.
std::vector<Block> npy_blocks(const std::string& file, std::uint64_t& records,
                              std::size_t& data_offset) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw ReadError(std::string("'") + file + "': cannot be read");
    std::string head(1 << 16, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    const io::NpyHeader h = io::npy_parse_header(head, file);
    const std::string expected = io::npy_header(npy_fields(), h.records);
    if (h.header_bytes != expected.size() || head.compare(0, expected.size(), expected) != 0)
        throw ReadError(std::string("'") + file +
                        "': not an NPY file of phasespace simulate (another dtype)");
    records = h.records;
    data_offset = h.header_bytes;
    in.clear();
    in.seekg(static_cast<std::streamoff>(data_offset));
    std::vector<Block> blocks;
    std::string chunk(kRecordBytes * 4096, '\0');
    std::uint64_t done = 0;
    while (done < records) {
        const std::uint64_t n = std::min<std::uint64_t>(records - done, 4096);
        in.read(chunk.data(), static_cast<std::streamsize>(n * kRecordBytes));
        if (static_cast<std::uint64_t>(in.gcount()) != n * kRecordBytes)
            throw ReadError(std::string("'") + file + "': the NPY data is cut short");
        for (std::uint64_t r = 0; r < n; ++r) {
            const char* rec = chunk.data() + r * kRecordBytes;
            std::int64_t spring = 0;
            std::memcpy(&spring, rec + 40, 8);
            const std::uint64_t begin = data_offset + (done + r) * kRecordBytes;
            if (blocks.empty() ||
                blocks.back().key.compare(0, kRunKeyBytes, rec, kRunKeyBytes) != 0)
                blocks.push_back({std::string(rec, kRunKeyBytes), begin, begin, spring, spring});
            blocks.back().end = begin + kRecordBytes;
            blocks.back().last_spring = spring;
        }
        done += n;
    }
    return blocks;
}

/// Checks that the shards hold the same runs and contiguous springs.
void check_shards(const std::vector<std::string>& shards,
                  const std::vector<std::vector<Block>>& blocks) {
    for (std::size_t i = 1; i < shards.size(); ++i) {
        if (blocks[i].size() != blocks[0].size() ||
            !std::equal(blocks[i].begin(), blocks[i].end(), blocks[0].begin(),
                        [](const Block& a, const Block& b) { return a.key == b.key; }))
            throw InvalidInput(std::string("merge: '") + shards[i] + "' holds other runs than '" +
                               shards[0] + "' (schemes or dt)");
        for (std::size_t r = 0; r < blocks[i].size(); ++r) {
            if (blocks[i][r].first_spring != blocks[i - 1][r].last_spring + 1)
                throw InvalidInput(std::string("merge: '") + shards[i] + "' starts at spring " +
                                   std::to_string(blocks[i][r].first_spring) + ", not at " +
                                   std::to_string(blocks[i - 1][r].last_spring + 1) + " where '" +
                                   shards[i - 1] + "' ends");
        }
    }
}

/// Appends bytes [begin, end) of `file` to `out`.
void copy_range(const std::string& file, std::uint64_t begin, std::uint64_t end,
                io::AtomicFile& out) {
    std::ifstream in(file, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(begin));
    std::string buf(1 << 20, '\0');
    while (begin < end) {
        const std::uint64_t n = std::min<std::uint64_t>(end - begin, buf.size());
        in.read(buf.data(), static_cast<std::streamsize>(n));
        if (static_cast<std::uint64_t>(in.gcount()) != n)
            throw ReadError(std::string("'") + file + "': changed while being merged");
        out.write(std::string_view(buf.data(), n));
        begin += n;
    }
}

void merge_records(DataFormat format, const std::vector<std::string>& shards,
                   const std::string& output) {
    std::vector<std::vector<Block>> blocks;
    std::uint64_t records = 0;
    for (const std::string& shard : shards) {
        if (format == DataFormat::csv) {
            bool header = false;
            blocks.push_back(csv_blocks(shard, header));
        } else {
            std::uint64_t n = 0;
            std::size_t offset = 0;
            blocks.push_back(npy_blocks(shard, n, offset));
            records += n;
        }
        if (blocks.back().empty())
            throw InvalidInput(std::string("merge: '") + shard + "' holds no samples");
    }
    check_shards(shards, blocks);
    io::AtomicFile out = open_output(output);
    if (format == DataFormat::csv) {
        if (blocks[0][0].first_spring == 0) out.write(kCsvHeader);
    } else {
        out.write(io::npy_header(npy_fields(), records));
    }
    for (std::size_t r = 0; r < blocks[0].size(); ++r)
        for (std::size_t i = 0; i < shards.size(); ++i)
            copy_range(shards[i], blocks[i][r].begin, blocks[i][r].end, out);
    out.commit();
}

void merge_hdf5(const std::vector<std::string>& shards, const std::string& output) {
    std::vector<std::unique_ptr<io::Hdf5SampleReader>> in;
    for (const std::string& s : shards) in.push_back(std::make_unique<io::Hdf5SampleReader>(s));
    const io::SampleFileLayout& first = in[0]->layout();
    io::SampleFileLayout layout = first;
    io::SpringColumns columns;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const io::SampleFileLayout& l = in[i]->layout();
        if (l.schemes != first.schemes || l.dt != first.dt)
            throw InvalidInput(std::string("merge: '") + shards[i] + "' holds other runs than '" +
                               shards[0] + "' (schemes or dt)");
        if (l.steps != first.steps || l.every != first.every ||
            l.sample_steps != first.sample_steps)
            throw InvalidInput(std::string("merge: '") + shards[i] +
                               "' holds other samples than '" + shards[0] + "' (steps or every)");
        const io::SpringColumns& c = in[i]->springs();
        if (i > 0 && c.spring.front() != columns.spring.back() + 1)
            throw InvalidInput(std::string("merge: '") + shards[i] + "' starts at spring " +
                               std::to_string(c.spring.front()) + ", not at " +
                               std::to_string(columns.spring.back() + 1) + " where '" +
                               shards[i - 1] + "' ends");
        columns.spring.insert(columns.spring.end(), c.spring.begin(), c.spring.end());
        columns.m.insert(columns.m.end(), c.m.begin(), c.m.end());
        columns.k.insert(columns.k.end(), c.k.begin(), c.k.end());
        columns.c.insert(columns.c.end(), c.c.begin(), c.c.end());
    }
    layout.springs = columns.spring.size();
    io::Hdf5SampleWriter out(output, layout, columns);
    const std::size_t samples = layout.samples(), block = sample_block_springs(samples);
    std::vector<double> q, v, e;
    for (std::size_t r = 0; r < layout.runs(); ++r) {
        for (std::size_t b = 0; b < layout.springs; b += block) {
            const std::size_t count = std::min(block, layout.springs - b);
            q.resize(count * samples);
            v.resize(count * samples);
            e.resize(count * samples);
            // the shards' parts of springs [b, b + count)
            std::size_t shard_first = 0;
            for (const auto& shard : in) {
                const std::size_t n = shard->layout().springs;
                const std::size_t lo = std::max(b, shard_first),
                                  hi = std::min(b + count, shard_first + n);
                if (lo < hi) {
                    const std::size_t at = (lo - b) * samples;
                    shard->read_block(r, lo - shard_first, hi - lo, q.data() + at, v.data() + at,
                                      e.data() + at);
                }
                shard_first += n;
            }
            out.write_block(r, b, count, q.data(), v.data(), e.data());
        }
    }
    out.commit();
}

}  // namespace

DataFormat data_format(const std::string& format, const std::string& output) {
    const std::string ext = output == "-" ? "" : std::filesystem::path(output).extension().string();
    const auto by_ext = [&]() -> int {
        if (ext == ".csv") return static_cast<int>(DataFormat::csv);
        if (ext == ".npy") return static_cast<int>(DataFormat::npy);
        if (ext == ".h5" || ext == ".hdf5") return static_cast<int>(DataFormat::hdf5);
        return -1;
    }();
    if (format.empty()) return by_ext < 0 ? DataFormat::csv : static_cast<DataFormat>(by_ext);
    int chosen = -1;
    if (format == "csv") chosen = static_cast<int>(DataFormat::csv);
    if (format == "npy") chosen = static_cast<int>(DataFormat::npy);
    if (format == "hdf5") chosen = static_cast<int>(DataFormat::hdf5);
    if (chosen < 0)
        throw InvalidInput(std::string("--format ") + one_line(format) +
                           ": unknown format (known: csv, npy, hdf5)");
    if (by_ext >= 0 && by_ext != chosen)
        throw InvalidInput(std::string("--format ") + format + ": -o '" + one_line(output) +
                           "' is a '" + one_line(ext) + "' file");
    return static_cast<DataFormat>(chosen);
}

SpringSlice parse_spring_slice(const std::string& text, std::size_t springs) {
    if (text.empty()) return {0, springs};
    const std::string flag = "--springs " + one_line(text.substr(0, 60)) + ": ";
    const std::size_t colon = text.find(':');
    if (colon == std::string::npos)
        throw InvalidInput(flag + "expected A:B (0-based springs A to B - 1; A: or :B)");
    const auto number = [&](std::string_view s, std::size_t fallback) {
        if (s.empty()) return fallback;
        std::size_t x = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
        if (ec != std::errc{} || end != s.data() + s.size())
            throw InvalidInput(flag + "expected A:B with whole numbers A < B");
        return x;
    };
    const std::string_view all(text);
    const SpringSlice slice{number(all.substr(0, colon), 0),
                            number(all.substr(colon + 1), springs)};
    if (slice.begin >= slice.end) throw InvalidInput(flag + "an empty slice (A must be below B)");
    if (slice.end > springs)
        throw InvalidInput(flag + "past the ensemble's " + std::to_string(springs) + " springs");
    return slice;
}

std::size_t sample_block_springs(std::size_t samples) {
    return io::sample_file_block_springs(samples);
}

std::unique_ptr<SampleSink> make_sample_sink(DataFormat format, const std::string& output,
                                             const SampleFileSpec& spec,
                                             const sim::Ensemble& springs) {
    switch (format) {
        case DataFormat::csv:
            return std::make_unique<CsvSink>(output, spec);
        case DataFormat::npy:
            return std::make_unique<NpySink>(output, spec);
        case DataFormat::hdf5:
            return std::make_unique<Hdf5Sink>(output, spec, springs);
    }
    PHASESPACE_CHECK(false);
    return nullptr;
}

void merge_sample_files(DataFormat format, const std::vector<std::string>& shards,
                        const std::string& output) {
    PHASESPACE_CHECK(!shards.empty());
    if (format == DataFormat::hdf5) {
        merge_hdf5(shards, output);
    } else {
        merge_records(format, shards, output);
    }
}

}  // namespace phasespace::app
