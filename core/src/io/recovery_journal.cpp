// SPDX-License-Identifier: GPL-3.0-or-later
// Layout (little-endian): "TRAJFILL-RECOVERY\n", u32 version, then the fields in the order of
// RecoveryJournal; strings and arrays are a u64 count then the items; a final u64 is the FNV-1a
// hash of every byte before it, so a journal torn by a crash while it was written is refused.
#include <trajfill/io/recovery_journal.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <ctime>
#include <map>

namespace trajfill {
namespace {

constexpr char kMagic[] = "TRAJFILL-RECOVERY\n";
constexpr std::size_t kMagicSize = sizeof(kMagic) - 1;
constexpr std::uint32_t kVersion = 1;

std::uint64_t fnv1a(std::span<const std::byte> bytes)
{
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const std::byte b : bytes) {
        h ^= static_cast<std::uint64_t>(b);
        h *= 0x100000001b3ull;
    }
    return h;
}

class Writer
{
public:
    std::vector<std::byte> out;

    void raw(const void* p, std::size_t n)
    {
        const auto* b = static_cast<const std::byte*>(p);
        out.insert(out.end(), b, b + n);
    }
    template <typename T>
    void num(T v)
    {
        static_assert(
            std::endian::native == std::endian::little, "recovery journals are written on little-endian hosts");
        raw(&v, sizeof v);
    }
    void str(const std::string& s)
    {
        num<std::uint64_t>(s.size());
        raw(s.data(), s.size());
    }
    template <typename T>
    void array(const std::vector<T>& v)
    {
        num<std::uint64_t>(v.size());
        raw(v.data(), v.size() * sizeof(T));
    }
};

class Reader
{
public:
    Reader(std::span<const std::byte> bytes, std::string name)
        : m_bytes(bytes)
        , m_name(std::move(name))
    {
    }

    bool failed() const { return !m_error.empty(); }
    Error error() const { return makeError(ErrorCode::Malformed, m_name + ": " + m_error); }
    void fail(const std::string& why)
    {
        if (m_error.empty())
            m_error = why;
    }
    std::size_t left() const { return m_bytes.size() - m_pos; }

    template <typename T>
    T num()
    {
        T v {};
        if (left() < sizeof v) {
            fail("the recovery file ends early (torn write?)");
            return v;
        }
        std::memcpy(&v, m_bytes.data() + m_pos, sizeof v);
        m_pos += sizeof v;
        return v;
    }
    /// A count of items of `itemSize` bytes that must still fit in the bytes left.
    std::size_t count(std::size_t itemSize)
    {
        const auto n = num<std::uint64_t>();
        if (failed())
            return 0;
        if (itemSize > 0 && n > left() / itemSize) {
            fail("a count of " + std::to_string(n) + " items does not fit in the " + std::to_string(left())
                + " bytes left");
            return 0;
        }
        return static_cast<std::size_t>(n);
    }
    std::string str()
    {
        const std::size_t n = count(1);
        std::string s(reinterpret_cast<const char*>(m_bytes.data() + m_pos), n);
        m_pos += n;
        return s;
    }
    template <typename T>
    std::vector<T> array()
    {
        const std::size_t n = count(sizeof(T));
        std::vector<T> v(n);
        if (n > 0) // an empty vector's data() may be null, which memcpy must not get
            std::memcpy(v.data(), m_bytes.data() + m_pos, n * sizeof(T));
        m_pos += n * sizeof(T);
        return v;
    }

private:
    std::span<const std::byte> m_bytes;
    std::string m_name;
    std::string m_error;
    std::size_t m_pos = 0;
};

void writeRecord(Writer& w, const FillRecord& r)
{
    w.str(r.marker);
    w.num<std::int64_t>(r.range.begin);
    w.num<std::int64_t>(r.range.end);
    w.str(r.method);
    w.num<std::uint64_t>(r.params.size());
    for (const auto& [k, v] : r.params) {
        w.str(k);
        w.str(v);
    }
    w.str(r.note);
    w.num<double>(r.estimatedErrorMm);
    w.num<double>(r.estimatedErrorSdMm);
    w.num<std::int32_t>(r.estimateTests);
}

FillRecord readRecord(Reader& r)
{
    FillRecord f;
    f.marker = r.str();
    f.range.begin = r.num<std::int64_t>();
    f.range.end = r.num<std::int64_t>();
    f.method = r.str();
    const std::size_t params = r.count(16);
    for (std::size_t i = 0; i < params && !r.failed(); ++i) {
        std::string k = r.str();
        f.params[k] = r.str();
    }
    f.note = r.str();
    f.estimatedErrorMm = r.num<double>();
    f.estimatedErrorSdMm = r.num<double>();
    f.estimateTests = r.num<std::int32_t>();
    return f;
}

bool sameRecord(const FillRecord& a, const FillRecord& b)
{
    return a.marker == b.marker && a.range.begin == b.range.begin && a.range.end == b.range.end && a.method == b.method
        && a.params == b.params && a.note == b.note;
}

} // namespace

RecoveryJournal makeRecoveryJournal(
    const Trial& current, const std::vector<std::pair<std::size_t, FrameRange>>& touched)
{
    RecoveryJournal j;
    j.sourcePath = current.source.path;
    j.writtenAt = static_cast<std::int64_t>(std::time(nullptr));
    j.frames = current.frameCount();
    for (const Marker& m : current.markers)
        j.labels.push_back(m.label);
    j.properties = propertiesOf(current);
    j.fills = current.fills;

    // Merge the ranges of each marker.
    std::map<std::size_t, std::vector<FrameRange>> byMarker;
    const auto frames = static_cast<std::int64_t>(current.frameCount());
    for (const auto& [m, r] : touched) {
        if (m >= current.markers.size())
            continue;
        const FrameRange cut { std::max<std::int64_t>(0, r.begin), std::min(frames, r.end) };
        if (cut.begin < cut.end)
            byMarker[m].push_back(cut);
    }
    for (auto& [m, ranges] : byMarker) {
        std::sort(
            ranges.begin(), ranges.end(), [](const FrameRange& a, const FrameRange& b) { return a.begin < b.begin; });
        std::vector<FrameRange> merged;
        for (const FrameRange& r : ranges) {
            if (!merged.empty() && r.begin <= merged.back().end)
                merged.back().end = std::max(merged.back().end, r.end);
            else
                merged.push_back(r);
        }
        const Trajectory& t = current.markers[m].traj;
        for (const FrameRange& r : merged) {
            TrajectoryPatch p;
            p.marker = m;
            p.range = r;
            const auto b = t.x.begin() + r.begin, e = t.x.begin() + r.end;
            p.x.assign(b, e);
            p.y.assign(t.y.begin() + r.begin, t.y.begin() + r.end);
            p.z.assign(t.z.begin() + r.begin, t.z.begin() + r.end);
            p.valid.assign(t.valid.begin() + r.begin, t.valid.begin() + r.end);
            if (t.hasResidual())
                p.residual.assign(t.residual.begin() + r.begin, t.residual.begin() + r.end);
            if (!t.cameraMask.empty())
                p.cameraMask.assign(t.cameraMask.begin() + r.begin, t.cameraMask.begin() + r.end);
            j.patches.push_back(std::move(p));
        }
    }
    return j;
}

std::vector<std::byte> encodeRecoveryJournal(const RecoveryJournal& j)
{
    Writer w;
    w.raw(kMagic, kMagicSize);
    w.num<std::uint32_t>(kVersion);
    w.str(j.sourcePath);
    w.num<std::uint64_t>(j.sourceSize);
    w.num<std::int64_t>(j.sourceModified);
    w.num<std::int64_t>(j.writtenAt);
    w.num<std::uint64_t>(j.frames);
    w.num<std::uint64_t>(j.labels.size());
    for (const std::string& l : j.labels)
        w.str(l);
    w.num<double>(j.properties.frameRate);
    w.str(j.properties.units);
    w.num<std::int64_t>(j.properties.firstFrame);
    w.num<std::uint64_t>(j.patches.size());
    for (const TrajectoryPatch& p : j.patches) {
        w.num<std::uint64_t>(p.marker);
        w.num<std::int64_t>(p.range.begin);
        w.num<std::int64_t>(p.range.end);
        w.array(p.x);
        w.array(p.y);
        w.array(p.z);
        w.array(p.valid);
        w.array(p.residual);
        w.array(p.cameraMask);
    }
    w.num<std::uint64_t>(j.fills.size());
    for (const FillRecord& r : j.fills)
        writeRecord(w, r);
    w.num<std::uint64_t>(fnv1a(w.out));
    return std::move(w.out);
}

Result<RecoveryJournal> decodeRecoveryJournal(std::span<const std::byte> bytes, const std::string& name)
{
    if (bytes.size() < kMagicSize + 4 + 8 || std::memcmp(bytes.data(), kMagic, kMagicSize) != 0)
        return makeError(ErrorCode::UnknownFormat, name + ": not a TrajFill recovery file");
    std::uint64_t stored = 0;
    std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
    if (stored != fnv1a(bytes.first(bytes.size() - 8)))
        return makeError(ErrorCode::Truncated, name + ": the recovery file is damaged (its checksum does not match)");
    Reader r(bytes.subspan(kMagicSize, bytes.size() - kMagicSize - 8), name);
    const auto version = r.num<std::uint32_t>();
    if (version != kVersion)
        return makeError(ErrorCode::Unsupported,
            name + ": recovery file version " + std::to_string(version) + " (this TrajFill reads version "
                + std::to_string(kVersion) + ")");
    RecoveryJournal j;
    j.sourcePath = r.str();
    j.sourceSize = r.num<std::uint64_t>();
    j.sourceModified = r.num<std::int64_t>();
    j.writtenAt = r.num<std::int64_t>();
    j.frames = r.num<std::uint64_t>();
    const std::size_t labels = r.count(8);
    for (std::size_t i = 0; i < labels && !r.failed(); ++i)
        j.labels.push_back(r.str());
    j.properties.frameRate = r.num<double>();
    j.properties.units = r.str();
    j.properties.firstFrame = r.num<std::int64_t>();
    const std::size_t patches = r.count(8 * 9);
    for (std::size_t i = 0; i < patches && !r.failed(); ++i) {
        TrajectoryPatch p;
        p.marker = static_cast<std::size_t>(r.num<std::uint64_t>());
        p.range.begin = r.num<std::int64_t>();
        p.range.end = r.num<std::int64_t>();
        p.x = r.array<double>();
        p.y = r.array<double>();
        p.z = r.array<double>();
        p.valid = r.array<std::uint8_t>();
        p.residual = r.array<float>();
        p.cameraMask = r.array<std::uint8_t>();
        const auto n = static_cast<std::size_t>(std::max<std::int64_t>(0, p.range.end - p.range.begin));
        if (!r.failed()
            && (p.range.begin < 0 || p.range.end <= p.range.begin || p.x.size() != n || p.y.size() != n
                || p.z.size() != n || p.valid.size() != n || (!p.residual.empty() && p.residual.size() != n)
                || (!p.cameraMask.empty() && p.cameraMask.size() != n)))
            r.fail("edit " + std::to_string(i + 1) + " has samples that do not match its frame range");
        j.patches.push_back(std::move(p));
    }
    const std::size_t fills = r.count(8 * 6);
    for (std::size_t i = 0; i < fills && !r.failed(); ++i)
        j.fills.push_back(readRecord(r));
    if (!r.failed() && r.left() != 0)
        r.fail(std::to_string(r.left()) + " bytes after the last record");
    if (r.failed())
        return r.error();
    return j;
}

std::string recoveryMismatch(const RecoveryJournal& j, const Trial& trial)
{
    if (j.frames != trial.frameCount())
        return "the trial has " + std::to_string(trial.frameCount()) + " frames, the recovered edits "
            + std::to_string(j.frames);
    if (j.labels.size() != trial.markers.size())
        return "the trial has " + std::to_string(trial.markers.size()) + " points, the recovered edits "
            + std::to_string(j.labels.size());
    for (std::size_t m = 0; m < j.labels.size(); ++m)
        if (j.labels[m] != trial.markers[m].label)
            return "point " + std::to_string(m + 1) + " is '" + trial.markers[m].label + "' in the trial and '"
                + j.labels[m] + "' in the recovered edits";
    for (const TrajectoryPatch& p : j.patches) {
        if (p.marker >= trial.markers.size() || p.range.end > static_cast<std::int64_t>(trial.frameCount()))
            return "an edit lies outside the trial";
        const Trajectory& t = trial.markers[p.marker].traj;
        if (p.residual.empty() != !t.hasResidual() || p.cameraMask.empty() != t.cameraMask.empty())
            return "an edit of " + trial.markers[p.marker].label + " has other sample fields than the trial";
    }
    if (trial.fills.size() > j.fills.size())
        return "the trial records more fills than the recovered edits";
    for (std::size_t i = 0; i < trial.fills.size(); ++i)
        if (!sameRecord(trial.fills[i], j.fills[i]))
            return "the trial's fill records differ from the recovered edits'";
    return {};
}

std::vector<TrajectoryPatch> recoveryPatches(const RecoveryJournal& j, const Trial& trial)
{
    std::vector<TrajectoryPatch> out = j.patches;
    for (TrajectoryPatch& p : out) {
        p.records.clear();
        p.recordsApplied = false;
    }
    if (!out.empty())
        out.front().records.assign(
            j.fills.begin() + static_cast<std::ptrdiff_t>(std::min(trial.fills.size(), j.fills.size())), j.fills.end());
    return out;
}

} // namespace trajfill
