// SPDX-License-Identifier: GPL-3.0-or-later
// C3D reader (C3D User Guide: header block, parameter section, 3D/analog data section).
// Every size taken from the file is checked against the file size before anything is allocated;
// where the header and the parameters disagree, the value the data confirm wins and a warning
// says so.
#include "io/c3d/c3d_internal.h"
#include "io/c3d/c3d_memory.h"
#include "io/c3d/c3d_numbers.h"
#include "io/c3d/c3d_params.h"

#include <trajfill/model/roles.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>

namespace trajfill::io::c3d {

namespace {

constexpr std::size_t kBlock = 512;

struct ParseError
{
    ErrorCode code;
    std::string message;
    std::optional<std::uint64_t> offset;
};

[[noreturn]] void fail(ErrorCode code, std::string message, std::optional<std::uint64_t> offset = std::nullopt)
{
    throw ParseError { code, std::move(message), offset };
}

/// A count or block number from a parameter: only finite values in [0, 2^32) (a float parameter
/// may hold anything).
std::optional<std::int64_t> toCount(std::optional<double> v)
{
    if (!v || !std::isfinite(*v) || *v < 0.0 || *v >= 4294967296.0)
        return std::nullopt;
    return static_cast<std::int64_t>(*v);
}

std::string fmtNumber(double v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

std::string hexByte(unsigned v)
{
    char buf[8];
    std::snprintf(buf, sizeof buf, "0x%02X", v & 0xFFu);
    return buf;
}

/// The 512-byte header converted to Intel order: 16-bit words swapped for MIPS, floats
/// (scale, rate, event times) re-encoded as IEEE little-endian; bytes and characters unchanged.
std::vector<std::uint8_t> headerToIntel(const std::uint8_t* h, Processor proc)
{
    std::vector<std::uint8_t> out(h, h + kBlock);
    if (proc == Processor::Intel)
        return out;
    auto word = [&](std::size_t at) { storeU16(out.data() + at, loadU16(h + at, proc)); };
    auto flt = [&](std::size_t at) { storeF32(out.data() + at, loadF32(h + at, proc)); };
    for (std::size_t at = 2; at < 12; at += 2)
        word(at);
    flt(12);
    word(16);
    word(18);
    flt(20);
    for (std::size_t at = 24; at < 304; at += 2)
        word(at);
    for (std::size_t at = 304; at < 376; at += 4)
        flt(at);
    // 376..393: display flags (bytes); 394: reserved word; 396..467: labels (chars).
    word(394);
    for (std::size_t at = 468; at < kBlock; at += 2)
        word(at);
    return out;
}

/// Parameter value bytes converted to Intel order.
std::vector<std::uint8_t> valueToIntel(const std::uint8_t* p, std::size_t n, std::int8_t type, Processor proc)
{
    std::vector<std::uint8_t> out(p, p + n);
    if (proc == Processor::Intel)
        return out;
    if (type == 2) {
        for (std::size_t i = 0; i + 2 <= n; i += 2)
            storeU16(out.data() + i, loadU16(p + i, proc));
    } else if (type == 4) {
        for (std::size_t i = 0; i + 4 <= n; i += 4)
            storeF32(out.data() + i, loadF32(p + i, proc));
    }
    return out;
}

struct Reader
{
    const std::uint8_t* data = nullptr;
    std::size_t size = 0;
    std::string name;
    const ReadOptions* options = nullptr;
    std::vector<std::string> warnings;
    Processor proc = Processor::Intel;

    void warn(std::string w) { warnings.push_back(std::move(w)); }

    Items parseParameters(std::size_t start);
    ReadOutcome run();
};

Items Reader::parseParameters(std::size_t start)
{
    Items items;
    std::size_t pos = start + 4;
    std::set<int> groupIds;
    auto damaged = [&](const std::string& why, std::size_t at) {
        warn("parameter section damaged at byte " + std::to_string(at) + " (" + why + "); kept the "
            + std::to_string(items.size()) + " items before it");
    };
    while (true) {
        if (pos + 2 > size) {
            damaged("it runs past the end of the file", pos);
            break;
        }
        const auto nameLen = static_cast<std::int8_t>(data[pos]);
        const auto id = static_cast<std::int8_t>(data[pos + 1]);
        if (nameLen == 0)
            break; // the normal end of the section
        const std::size_t len = static_cast<std::size_t>(std::abs(static_cast<int>(nameLen)));
        const std::size_t offPos = pos + 2 + len;
        if (offPos + 2 > size) {
            damaged("an item runs past the end of the file", pos);
            break;
        }
        if (id == 0) {
            damaged("an item with group id 0", pos);
            break;
        }
        Item it;
        it.locked = nameLen < 0;
        it.name.assign(reinterpret_cast<const char*>(data + pos + 2), len);
        const int offset = loadI16(data + offPos, proc);
        const std::size_t next = offset > 0 ? offPos + static_cast<std::size_t>(offset) : 0;
        std::size_t cur = offPos + 2;
        if (id < 0) {
            it.isGroup = true;
            it.groupId = -static_cast<int>(id);
        } else {
            it.groupId = id;
            if (cur + 2 > size) {
                damaged("a parameter runs past the end of the file", pos);
                break;
            }
            it.type = static_cast<std::int8_t>(data[cur]);
            const std::size_t nd = data[cur + 1];
            cur += 2;
            if (it.type != -1 && it.type != 1 && it.type != 2 && it.type != 4) {
                damaged("parameter " + it.name + " has type " + std::to_string(it.type), pos);
                break;
            }
            if (cur + nd > size) {
                damaged("parameter " + it.name + " dimensions run past the end of the file", pos);
                break;
            }
            it.dims.assign(data + cur, data + cur + nd);
            cur += nd;
            std::size_t count = 1;
            for (auto d : it.dims)
                count *= d;
            const std::size_t bytes = count * static_cast<std::size_t>(std::abs(static_cast<int>(it.type)));
            if (cur + bytes > size || (next != 0 && cur + bytes > next)) {
                damaged("the value of parameter " + it.name + " (" + std::to_string(bytes) + " bytes) overruns "
                        + (cur + bytes > size ? "the end of the file" : "the next item"),
                    pos);
                break;
            }
            it.data = valueToIntel(data + cur, bytes, it.type, proc);
            cur += bytes;
        }
        // Description: optional in practice (some writers point the offset right after the data).
        const std::size_t limit = next != 0 ? std::min(next, size) : size;
        if (cur < limit) {
            const std::size_t dl = data[cur];
            if (cur + 1 + dl <= limit)
                it.description.assign(reinterpret_cast<const char*>(data + cur + 1), dl);
        }
        if (it.isGroup) {
            if (!groupIds.insert(it.groupId).second)
                warn("parameter group id " + std::to_string(it.groupId) + " appears twice (" + it.name + ")");
        }
        items.push_back(std::move(it));
        if (offset == 0)
            break; // last item
        if (offset < 0 || next <= pos) {
            damaged("an item points backwards (offset " + std::to_string(offset) + ")", offPos);
            break;
        }
        pos = next;
    }
    return items;
}

int decodeWorkers(std::size_t samples)
{
    if (samples < (1u << 20))
        return 1;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw >= 2 ? 2 : 1;
}

ReadOutcome Reader::run()
{
    if (size == 0)
        fail(ErrorCode::Truncated, name + ": the file is empty (0 bytes)");
    if (size >= 2 && data[1] != 0x50)
        fail(ErrorCode::Malformed,
            name + ": not a C3D file: the second byte is " + hexByte(data[1]) + ", a C3D header has 0x50 there", 1);
    if (size < kBlock)
        fail(ErrorCode::Truncated,
            name + ": the file is " + std::to_string(size) + " bytes, shorter than the 512-byte C3D header");
    const unsigned paramBlock = data[0];
    if (paramBlock == 0)
        fail(ErrorCode::Malformed, name + ": not a C3D file: the header points to parameter block 0", 0);
    const std::size_t paramStart = (static_cast<std::size_t>(paramBlock) - 1) * kBlock;
    if (paramStart + 4 > size)
        fail(ErrorCode::Truncated,
            name + ": the parameter section starts at block " + std::to_string(paramBlock) + " (byte "
                + std::to_string(paramStart) + "), past the end of the file (" + std::to_string(size) + " bytes)",
            0);
    const unsigned procByte = data[paramStart + 3];
    if (procByte == 84 || procByte == 85 || procByte == 86)
        proc = static_cast<Processor>(procByte);
    else
        warn("unknown processor type " + std::to_string(procByte) + " at byte " + std::to_string(paramStart + 3)
            + "; reading as Intel");

    C3dMeta meta;
    meta.processor = proc;
    meta.header = headerToIntel(data, proc);
    const std::uint8_t* h = meta.header.data();
    auto hU16 = [&](std::size_t at) { return static_cast<std::int64_t>(loadU16(h + at, Processor::Intel)); };
    const std::int64_t hPoints = hU16(2);
    const std::int64_t hAnalogPerFrame = hU16(4);
    const std::int64_t hFirst = hU16(6);
    const std::int64_t hLast = hU16(8);
    const float hScale = intelF32(h + 12);
    const std::int64_t hDataStart = hU16(16);
    const float hRate = intelF32(h + 20);

    meta.items = parseParameters(paramStart);
    const Items& items = meta.items;
    if (items.empty())
        warn("the parameter section holds no groups; using the header alone");

    // --- points: count and storage
    std::int64_t nPoints = hPoints;
    if (const auto used = toCount(firstNumber(findParam(items, "POINT", "USED"), true))) {
        const auto u = *used;
        if (u > 65535) {
            warn("POINT:USED says " + std::to_string(u) + " points, more than C3D can hold; using the header's "
                + std::to_string(hPoints));
        } else if (u != hPoints) {
            warn("POINT:USED says " + std::to_string(u) + " points, the header " + std::to_string(hPoints)
                + "; using POINT:USED");
            nPoints = u;
        }
    }
    double scale = static_cast<double>(hScale);
    if (const auto s = firstNumber(findParam(items, "POINT", "SCALE"))) {
        if (std::isfinite(*s) && *s != 0.0) {
            if (std::isfinite(scale) && scale != 0.0 && std::fabs(*s - scale) > 1e-6 * std::fabs(scale))
                warn("POINT:SCALE (" + fmtNumber(*s) + ") and the header scale (" + fmtNumber(scale)
                    + ") differ; using POINT:SCALE");
            scale = *s;
        }
    }
    if (!std::isfinite(scale) || scale == 0.0) {
        warn("the point scale is " + fmtNumber(scale) + "; reading as float data with scale -1");
        scale = -1.0;
    }
    const bool isFloat = scale < 0.0;
    const double absScale = std::fabs(scale);
    meta.floatStorage = isFloat;
    meta.pointScale = static_cast<float>(scale);
    const std::size_t word = isFloat ? 4 : 2;

    // --- rate
    double rate = static_cast<double>(hRate);
    const auto pRate = firstNumber(findParam(items, "POINT", "RATE"));
    if (!(std::isfinite(rate) && rate > 0.0)) {
        if (pRate && std::isfinite(*pRate) && *pRate > 0.0)
            rate = *pRate;
        else
            rate = 0.0;
    } else if (pRate && std::isfinite(*pRate) && *pRate > 0.0 && std::fabs(*pRate - rate) > 1e-3 * rate) {
        warn("POINT:RATE (" + fmtNumber(*pRate) + " Hz) and the header rate (" + fmtNumber(rate)
            + " Hz) differ; using the header");
    }

    // --- analog layout: every source of the words per frame, checked against the data below
    std::int64_t channels = 0;
    if (const auto used = toCount(firstNumber(findParam(items, "ANALOG", "USED"), true)))
        channels = *used;
    else if (hAnalogPerFrame > 0)
        warn("the header announces " + std::to_string(hAnalogPerFrame)
            + " analog samples per frame but there is no ANALOG:USED; analog data skipped as unlabelled words");
    const auto aRate = firstNumber(findParam(items, "ANALOG", "RATE"));
    // Candidates for the analog samples per frame of each channel, in order of trust.
    struct Layout
    {
        std::int64_t spf;
        std::string who;
    };
    std::vector<Layout> layouts;
    auto addLayout = [&](std::int64_t s, const std::string& who) {
        if (s <= 0 || s > 65535)
            return;
        for (auto& l : layouts)
            if (l.spf == s)
                return;
        layouts.push_back({ s, who });
    };
    if (channels > 0) {
        if (hAnalogPerFrame > 0 && hAnalogPerFrame % channels == 0)
            addLayout(hAnalogPerFrame / channels,
                "the header (" + std::to_string(hAnalogPerFrame)
                    + " analog words per frame / ANALOG:USED = " + std::to_string(channels) + ")");
        else if (hAnalogPerFrame > 0)
            warn("the header's analog sample count (" + std::to_string(hAnalogPerFrame)
                + ") does not fit ANALOG:USED = " + std::to_string(channels));
        addLayout(hU16(18), "the header's samples-per-frame word");
        if (aRate && rate > 0 && std::isfinite(*aRate) && *aRate > 0 && *aRate / rate < 65536.0) {
            const double ratio = *aRate / rate;
            const auto r = std::llround(ratio);
            if (r >= 1 && std::fabs(ratio - static_cast<double>(r)) <= 0.01 * ratio)
                addLayout(r, "ANALOG:RATE / POINT:RATE");
        }
    }
    const bool anyWords = nPoints > 0 || channels > 0 || hAnalogPerFrame > 0;

    // --- data start
    const auto pDataStart = toCount(firstNumber(findParam(items, "POINT", "DATA_START"), true));
    auto validStart = [&](std::int64_t b) {
        return b > static_cast<std::int64_t>(paramBlock) && static_cast<std::size_t>(b - 1) * kBlock <= size;
    };
    std::int64_t dataStart = hDataStart;
    if (!validStart(dataStart)) {
        if (pDataStart && validStart(*pDataStart)) {
            warn("the header's data start block " + std::to_string(hDataStart)
                + " is impossible; using POINT:DATA_START = " + std::to_string(*pDataStart));
            dataStart = *pDataStart;
        } else if (anyWords) {
            fail(ErrorCode::Malformed,
                name + ": the data section start (block " + std::to_string(hDataStart) + ") lies outside the file ("
                    + std::to_string(size) + " bytes)",
                16);
        } else {
            dataStart = 0;
        }
    } else if (pDataStart && *pDataStart != dataStart) {
        warn("POINT:DATA_START (" + std::to_string(*pDataStart) + ") contradicts the header ("
            + std::to_string(hDataStart) + "); using the header");
    }
    const std::size_t dataOffset = dataStart > 0 ? static_cast<std::size_t>(dataStart - 1) * kBlock : size;
    const std::size_t dataBytes = size - std::min(size, dataOffset);

    // --- frame counts the header and the parameters claim (checked against the data below)
    std::int64_t nHeader = hLast >= hFirst ? hLast - hFirst + 1 : 0;
    const auto pFrames = toCount(firstNumber(findParam(items, "POINT", "FRAMES"), true));
    const auto pLong = toCount(firstNumber(findParam(items, "POINT", "LONG_FRAMES")));
    std::int64_t first = hFirst;
    std::optional<std::int64_t> actualFirst, actualLast;
    {
        const Item* s = findParam(items, "TRIAL", "ACTUAL_START_FIELD");
        const Item* e = findParam(items, "TRIAL", "ACTUAL_END_FIELD");
        if (s && e) {
            const auto sv = numbers(*s, true);
            const auto ev = numbers(*e, true);
            if (sv.size() >= 2 && ev.size() >= 2) {
                actualFirst = toCount(sv[0] + sv[1] * 65536.0);
                actualLast = toCount(ev[0] + ev[1] * 65536.0);
                if (!actualFirst || !actualLast)
                    actualFirst = actualLast = std::nullopt;
            }
        }
    }
    const bool headerSaturated = hLast == 65535 || hLast < hFirst;
    std::vector<std::pair<std::string, std::int64_t>> candidates; // in order of trust
    if (actualFirst && actualLast && *actualLast >= *actualFirst)
        candidates.emplace_back("TRIAL:ACTUAL_START_FIELD/END_FIELD", *actualLast - *actualFirst + 1);
    if (pLong && *pLong > 0)
        candidates.emplace_back("POINT:LONG_FRAMES", *pLong);
    if (!headerSaturated && nHeader > 0)
        candidates.insert(candidates.begin(), { "the header", nHeader });
    if (pFrames && *pFrames > 0)
        candidates.emplace_back("POINT:FRAMES", *pFrames);
    // A header at its 16-bit limit is the last resort.
    if (headerSaturated && nHeader > 0)
        candidates.emplace_back("the header", nHeader);
    // The layout: where the sources agree, theirs; where they disagree, the one whose frames fill
    // the data section exactly (a claimed frame count of them, up to one block of padding).
    std::int64_t spf = 0;
    if (channels > 0) {
        auto frameBytesFor = [&](std::int64_t s) {
            return static_cast<std::size_t>(nPoints * 4 + channels * s) * word;
        };
        auto fits = [&](std::int64_t s) -> std::int64_t {
            const std::size_t fb = frameBytesFor(s);
            for (const auto& [who, n] : candidates) {
                (void)who;
                if (n <= 0 || fb == 0 || static_cast<std::uint64_t>(n) > dataBytes / fb)
                    continue;
                const std::size_t used = static_cast<std::size_t>(n) * fb;
                if (dataBytes - used <= kBlock)
                    return n;
            }
            return 0;
        };
        if (layouts.empty()) {
            spf = 1;
            warn("cannot tell the analog samples per frame; assuming 1");
        } else if (layouts.size() == 1) {
            spf = layouts.front().spf;
        } else {
            std::string said;
            for (const auto& l : layouts)
                said += (said.empty() ? "" : ", ") + l.who + " says " + std::to_string(l.spf);
            std::vector<std::size_t> fitting;
            std::int64_t fitFrames = 0;
            for (std::size_t i = 0; i < layouts.size(); ++i)
                if (const auto n = fits(layouts[i].spf)) {
                    fitting.push_back(i);
                    fitFrames = n;
                }
            const std::string section = "the data section (" + std::to_string(dataBytes) + " bytes from block "
                + std::to_string(dataStart) + ")";
            if (fitting.size() == 1) {
                const Layout& l = layouts[fitting.front()];
                spf = l.spf;
                warn("analog samples per frame: " + said + "; " + section + " fits only " + std::to_string(spf) + " ("
                    + std::to_string(fitFrames) + " frames of " + std::to_string(frameBytesFor(spf)) + " bytes); using "
                    + std::to_string(spf));
            } else {
                spf = layouts.front().spf;
                warn("analog samples per frame: " + said + "; " + section
                    + (fitting.empty() ? " fits none of them" : " fits more than one of them") + "; using "
                    + std::to_string(spf) + " (" + layouts.front().who
                    + "): the analog data and the frames may be misread");
            }
        }
    }
    // Words per frame: points then analog. Without ANALOG:USED the header count still takes room.
    const std::int64_t analogWords = channels > 0 ? channels * spf : hAnalogPerFrame;
    const std::size_t frameBytes = static_cast<std::size_t>(nPoints * 4 + analogWords) * word;
    const std::uint64_t avail = frameBytes > 0 ? dataBytes / frameBytes : std::numeric_limits<std::uint64_t>::max();

    std::int64_t frames = 0;
    std::string chosenFrom;
    if (!candidates.empty()) {
        frames = candidates.front().second;
        chosenFrom = candidates.front().first;
        const bool truncated = static_cast<std::uint64_t>(frames) > avail;
        if (truncated) {
            // Every count the file's data cannot hold goes into one warning ("the header and
            // POINT:FRAMES say 263 frames but the file holds only 137 ..."), never into a second
            // one that would name one of them as confirmed.
            std::int64_t best = -1;
            for (const auto& [who, n] : candidates)
                if (static_cast<std::uint64_t>(n) <= avail && n > best) {
                    best = n;
                    chosenFrom = who;
                }
            frames = best >= 0 ? best : static_cast<std::int64_t>(avail);
            if (best < 0)
                chosenFrom = "the frames the file holds";
            std::vector<std::pair<std::int64_t, std::string>> claims; // count -> who, in order of trust
            for (const auto& [who, n] : candidates) {
                if (static_cast<std::uint64_t>(n) <= avail)
                    continue;
                auto it = std::find_if(claims.begin(), claims.end(), [n = n](const auto& c) { return c.first == n; });
                if (it == claims.end())
                    claims.emplace_back(n, who);
                else if (it->second.find(who) == std::string::npos)
                    it->second += " and " + who;
            }
            std::string said;
            for (const auto& [n, who] : claims)
                said += (said.empty() ? "" : ", ") + who + (who.find(" and ") != std::string::npos ? " say " : " says ")
                    + std::to_string(n);
            warn(said + " frames but the file holds only " + std::to_string(avail) + " complete frames; reading "
                + std::to_string(frames) + (best >= 0 ? " (as " + chosenFrom + " says)" : ""));
        }
        for (const auto& [who, n] : candidates) {
            if (n == frames || who == chosenFrom)
                continue;
            if (truncated && static_cast<std::uint64_t>(n) > avail)
                continue; // said in the truncation warning
            if (n == 65535 || (who == "the header" && headerSaturated))
                continue; // a 16-bit field at its limit: the longer count lives elsewhere
            warn(who + " says " + std::to_string(n) + " frames; using " + std::to_string(frames) + " (" + chosenFrom
                + ", which the data confirm)");
        }
    } else if (frameBytes > 0 && avail > 0) {
        frames = static_cast<std::int64_t>(avail);
        warn("no frame count in the header or parameters; reading the " + std::to_string(frames)
            + " frames the file holds");
    }
    if (chosenFrom == "TRIAL:ACTUAL_START_FIELD/END_FIELD" && actualFirst)
        first = *actualFirst;
    else if (headerSaturated && actualFirst)
        first = *actualFirst;
    if (frames > 0 && frameBytes == 0) {
        // No point and no analog words per frame: the bytes hold no frame at all, whatever the
        // count says (a 1 KB file claiming 2^32-1 frames would otherwise become a trial of that
        // many empty frames and a text export of gigabytes).
        warn("the file claims " + std::to_string(frames)
            + " frames but holds no point or analog data; read as 0 frames");
        frames = 0;
    }

    // --- labels
    Trial trial;
    trial.frameRate = rate;
    trial.firstFrame = first;
    std::string units = firstString(findParam(items, "POINT", "UNITS"));
    trial.units = units.empty() ? "mm" : units;
    auto labels = stringList(items, "POINT", "LABELS");
    auto descriptions = stringList(items, "POINT", "DESCRIPTIONS");
    if (static_cast<std::int64_t>(labels.size()) < nPoints && nPoints > 0) {
        warn("POINT:LABELS names " + std::to_string(labels.size()) + " of " + std::to_string(nPoints)
            + " points; the others are named by number");
    }
    {
        std::map<std::string, int> seen;
        int blank = 0;
        for (std::int64_t i = 0; i < nPoints && i < static_cast<std::int64_t>(labels.size()); ++i) {
            if (labels[static_cast<std::size_t>(i)].empty())
                ++blank;
            else
                ++seen[labels[static_cast<std::size_t>(i)]];
        }
        if (blank > 0)
            warn(std::to_string(blank) + " point label(s) are blank");
        for (const auto& [l, n] : seen)
            if (n > 1)
                warn("point label \"" + l + "\" appears " + std::to_string(n) + " times");
    }

    // --- decode points
    const auto nFrames = static_cast<std::size_t>(frames);
    const bool haveData = frameBytes > 0 && nFrames > 0;
    trial.markers.resize(static_cast<std::size_t>(nPoints));
    for (std::int64_t m = 0; m < nPoints; ++m) {
        Marker& mk = trial.markers[static_cast<std::size_t>(m)];
        const auto mi = static_cast<std::size_t>(m);
        mk.label = mi < labels.size() ? labels[mi] : "Point" + std::to_string(m + 1);
        mk.description = mi < descriptions.size() ? descriptions[mi] : std::string();
    }
    // Exactly 0,0,0 with a valid residual: missing for a physical marker (writers that code gaps
    // so), a valid sample for a model output or computed point (a power or an origin can be 0,0,0).
    // The roles from the names and the POINT:ANGLES/FORCES/MOMENTS/POWERS/SCALARS/REACTIONS lists,
    // as assignPointRoles gives them (with no samples, only those rules apply).
    std::vector<std::uint8_t> zeroIsMissing(static_cast<std::size_t>(nPoints), 1);
    {
        Trial probe;
        probe.markers.resize(static_cast<std::size_t>(nPoints));
        for (std::size_t m = 0; m < probe.markers.size(); ++m)
            probe.markers[m].label = trial.markers[m].label;
        probe.c3d = C3dMeta {};
        probe.c3d->items = items;
        assignPointRoles(probe);
        for (std::size_t m = 0; m < probe.markers.size(); ++m) {
            const PointRole role = probe.markers[m].role;
            zeroIsMissing[m] = role == PointRole::Marker || role == PointRole::Unlabeled ? 1 : 0;
        }
    }
    std::atomic<std::size_t> nonFinite[2] = { 0, 0 };
    std::atomic<bool> cancelled { false };
    const auto nMarkers = static_cast<std::size_t>(nPoints);
    const int workers = decodeWorkers(nMarkers * nFrames);
    const bool twoThreads = workers > 1 && nMarkers >= 2;
    const bool intelFloat = isFloat && proc == Processor::Intel && std::endian::native == std::endian::little;
    // Frames each decoding thread has finished; the reporting thread hands the bytes of the frames
    // both have passed to options->inputDone (points only: the analog pass reads the frames again).
    std::atomic<std::size_t> framesDone[2] = { 0, 0 };
    std::size_t framesReleased = 0;
    const bool release = options->inputDone && channels == 0;
    auto decodeMarkers = [&](std::size_t mBegin, std::size_t mEnd, bool reportProgress) {
        for (std::size_t m = mBegin; m < mEnd; ++m) {
            Trajectory& t = trial.markers[m].traj;
            resizeLarge(t.x, nFrames);
            resizeLarge(t.y, nFrames);
            resizeLarge(t.z, nFrames);
            resizeLarge(t.valid, nFrames);
            resizeLarge(t.residual, nFrames);
            resizeLarge(t.cameraMask, nFrames);
        }
        if (!haveData)
            return;
        // Blocks of frames that stay in cache while each marker of the block is decoded.
        constexpr std::size_t kChunk = 256;
        std::size_t sinceReport = 0;
        std::size_t badSamples = 0;
        for (std::size_t f0 = 0; f0 < nFrames; f0 += kChunk) {
            if (cancelled.load(std::memory_order_relaxed))
                break;
            const std::size_t f1 = std::min(nFrames, f0 + kChunk);
            for (std::size_t m = mBegin; m < mEnd; ++m) {
                const bool zeroMissing = zeroIsMissing[m] != 0;
                Trajectory& t = trial.markers[m].traj;
                double* X = t.x.data();
                double* Y = t.y.data();
                double* Z = t.z.data();
                std::uint8_t* V = t.valid.data();
                float* R = t.residual.data();
                std::uint8_t* C = t.cameraMask.data();
                const std::uint8_t* p = data + dataOffset + f0 * frameBytes + m * 4 * word;
                for (std::size_t f = f0; f < f1; ++f, p += frameBytes) {
                    double x, y, z;
                    std::int32_t w;
                    bool missing;
                    if (isFloat) {
                        float fx, fy, fz, fw;
                        if (intelFloat) {
                            // The common case: the four words are already IEEE little-endian.
                            float q[4];
                            std::memcpy(q, p, sizeof q);
                            fx = q[0];
                            fy = q[1];
                            fz = q[2];
                            fw = q[3];
                        } else {
                            fx = loadF32(p, proc);
                            fy = loadF32(p + 4, proc);
                            fz = loadF32(p + 8, proc);
                            fw = loadF32(p + 12, proc);
                        }
                        x = fx;
                        y = fy;
                        z = fz;
                        // A valid residual with an infinite or NaN coordinate (or an infinite
                        // residual) is no sample: missing, and counted for one warning.
                        const bool finite = std::isfinite(fx) && std::isfinite(fy) && std::isfinite(fz);
                        const bool infiniteResidual = std::isinf(fw) && fw > 0.0f;
                        missing = !(fw >= 0.0f) || !finite || infiniteResidual;
                        if (fw >= 0.0f && (!finite || infiniteResidual))
                            ++badSamples;
                        w = missing ? -1 : (fw < 65536.0f ? static_cast<std::int32_t>(fw) : 0xFFFF);
                    } else {
                        x = loadI16(p, proc) * absScale;
                        y = loadI16(p + 2, proc) * absScale;
                        z = loadI16(p + 4, proc) * absScale;
                        w = loadI16(p + 6, proc);
                        missing = w < 0;
                    }
                    if (!missing && zeroMissing && x == 0.0 && y == 0.0 && z == 0.0) {
                        // A physical marker at exactly 0,0,0 (writers that code gaps so): missing,
                        // with its residual word kept so that it is written back as it was.
                        X[f] = 0.0;
                        Y[f] = 0.0;
                        Z[f] = 0.0;
                        V[f] = 0;
                        R[f] = static_cast<float>((w & 0xFF) * absScale);
                        C[f] = static_cast<std::uint8_t>((w >> 8) & 0xFF);
                    } else if (missing) {
                        X[f] = std::isfinite(x) ? x : 0.0;
                        Y[f] = std::isfinite(y) ? y : 0.0;
                        Z[f] = std::isfinite(z) ? z : 0.0;
                        V[f] = 0;
                        R[f] = -1.0f;
                        C[f] = 0;
                    } else {
                        X[f] = x;
                        Y[f] = y;
                        Z[f] = z;
                        V[f] = 1;
                        R[f] = static_cast<float>((w & 0xFF) * absScale);
                        C[f] = static_cast<std::uint8_t>((w >> 8) & 0xFF);
                    }
                }
            }
            framesDone[reportProgress ? 0 : 1].store(f1, std::memory_order_release);
            if (release && reportProgress) {
                const std::size_t both = std::min(framesDone[0].load(std::memory_order_acquire),
                    twoThreads ? framesDone[1].load(std::memory_order_acquire) : f1);
                if ((both - framesReleased) * frameBytes >= (std::size_t { 8 } << 20)) {
                    options->inputDone(dataOffset + framesReleased * frameBytes, (both - framesReleased) * frameBytes);
                    framesReleased = both;
                }
            }
            sinceReport += f1 - f0;
            if (reportProgress && options->progress && sinceReport >= 8192) {
                sinceReport = 0;
                if (!options->progress(0.9 * static_cast<double>(f1) / static_cast<double>(nFrames))) {
                    cancelled = true;
                    break;
                }
            }
        }
        nonFinite[reportProgress ? 0 : 1] += badSamples;
    };
    if (twoThreads) {
        const std::size_t half = nMarkers / 2;
        std::thread other([&] { decodeMarkers(half, nMarkers, false); });
        decodeMarkers(0, half, true);
        other.join();
    } else {
        decodeMarkers(0, nMarkers, true);
    }
    if (release && !cancelled && haveData && framesReleased < nFrames)
        options->inputDone(dataOffset + framesReleased * frameBytes, (nFrames - framesReleased) * frameBytes);
    if (cancelled)
        fail(ErrorCode::Cancelled, name + ": reading cancelled");
    if (nPoints == 0)
        trial.setFrameCountHint(nFrames);
    if (const std::size_t bad = nonFinite[0] + nonFinite[1]; bad > 0)
        warn(std::to_string(bad) + " sample(s) have an infinite or NaN coordinate or residual; read as missing");
    {
        std::size_t neverSeen = 0;
        for (const auto& mk : trial.markers)
            if (nFrames > 0 && mk.traj.validCount() == 0)
                ++neverSeen;
        if (neverSeen > 0)
            warn(std::to_string(neverSeen) + " point(s) are missing in every frame");
    }

    // --- analog
    meta.frames = frames;
    if (channels > 0 && haveData) {
        const auto nc = static_cast<std::size_t>(channels);
        const auto ns = static_cast<std::size_t>(spf);
        meta.analogChannels = static_cast<int>(channels);
        meta.analogSamplesPerFrame = static_cast<int>(spf);
        meta.analogWordSize = static_cast<int>(word);
        resizeLarge(meta.analogRaw, nFrames * nc * ns * word);
        const bool unsignedInts = sameName(firstString(findParam(items, "ANALOG", "FORMAT")), "UNSIGNED");
        auto offsets = numberList(items, "ANALOG", "OFFSET");
        auto scales = numberList(items, "ANALOG", "SCALE");
        const double gen = firstNumber(findParam(items, "ANALOG", "GEN_SCALE")).value_or(1.0);
        offsets.resize(std::max(offsets.size(), nc), 0.0);
        scales.resize(std::max(scales.size(), nc), 1.0);
        if (unsignedInts && !isFloat) {
            // OFFSET of unsigned data is stored as int16 but means 0..65535.
            const Item* o = findParam(items, "ANALOG", "OFFSET");
            if (o && o->type == 2) {
                const auto uo = numbers(*o, true);
                for (std::size_t c = 0; c < uo.size() && c < offsets.size(); ++c)
                    offsets[c] = uo[c];
            }
        }
        trial.analog.rate = aRate && std::isfinite(*aRate) && *aRate > 0 ? *aRate : rate * static_cast<double>(spf);
        trial.analog.samplesPerFrame = static_cast<int>(spf);
        trial.analog.labels = stringList(items, "ANALOG", "LABELS");
        trial.analog.units = stringList(items, "ANALOG", "UNITS");
        trial.analog.labels.resize(nc);
        trial.analog.units.resize(nc);
        for (std::size_t c = 0; c < nc; ++c)
            if (trial.analog.labels[c].empty())
                trial.analog.labels[c] = "Channel" + std::to_string(c + 1);
        trial.analog.channels.assign(nc, std::vector<float>(nFrames * ns));
        const std::size_t pointBytes = nMarkers * 4 * word;
        std::uint8_t* raw = meta.analogRaw.data();
        for (std::size_t f = 0; f < nFrames; ++f) {
            const std::uint8_t* p = data + dataOffset + f * frameBytes + pointBytes;
            for (std::size_t s = 0; s < ns; ++s) {
                for (std::size_t c = 0; c < nc; ++c, p += word, raw += word) {
                    double v;
                    if (isFloat) {
                        const float fv = loadF32(p, proc);
                        storeF32(raw, fv);
                        v = fv;
                    } else {
                        const std::uint16_t u = loadU16(p, proc);
                        storeU16(raw, u);
                        v = unsignedInts ? static_cast<double>(u) : static_cast<double>(static_cast<std::int16_t>(u));
                    }
                    trial.analog.channels[c][f * ns + s] = static_cast<float>((v - offsets[c]) * scales[c] * gen);
                }
            }
        }
    }
    if (options->progress && !options->progress(0.95))
        fail(ErrorCode::Cancelled, name + ": reading cancelled");

    // --- events and provenance
    trial.events = decodeEvents(items, meta.header);
    trial.fills = decodeFills(items, trial.firstFrame);
    // A trial whose first frame C3D cannot hold (before 0, or past 2^32-1) was written by
    // TrajFill numbered from 1, its own first frame kept in TRAJFILL:FIRST_FRAME: restored here.
    if (const Item* ff = findParam(items, kFillGroup, "FIRST_FRAME"); ff && trial.firstFrame == 1) {
        const std::string text = firstString(ff);
        std::int64_t original = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, original);
        if (ec == std::errc() && ptr == end && !text.empty() && original != 1 && original > -(std::int64_t { 1 } << 62)
            && original < (std::int64_t { 1 } << 62)) {
            warn("the file numbers its frames from 1; TrajFill saved it from a trial whose first frame was "
                + std::to_string(original) + " (which C3D cannot hold) and restores that numbering");
            trial.firstFrame = original;
        }
    }

    trial.source.format = "c3d";
    trial.source.detail = meta.processorName() + (isFloat ? " float" : " int16 (scale " + fmtNumber(absScale) + ")");
    trial.c3d = std::move(meta);

    ReadOutcome out;
    out.trial = std::move(trial);
    out.warnings = std::move(warnings);
    if (options->progress)
        (void)options->progress(1.0);
    return out;
}

} // namespace

int sniffC3d(std::span<const std::byte> head)
{
    if (head.size() < 2)
        return 0;
    const auto b0 = static_cast<unsigned>(head[0]);
    const auto b1 = static_cast<unsigned>(head[1]);
    if (b1 != 0x50 || b0 == 0)
        return 0;
    const std::size_t paramStart = (static_cast<std::size_t>(b0) - 1) * kBlock;
    if (paramStart + 4 <= head.size()) {
        const auto proc = static_cast<unsigned>(head[paramStart + 3]);
        return proc >= 84 && proc <= 86 ? 95 : 10;
    }
    // The parameter section lies beyond what we were shown: plausible if the header looks sane.
    return head.size() >= kBlock ? 40 : 20;
}

Result<ReadOutcome> readC3d(std::span<const std::byte> bytes, const std::string& name, const ReadOptions& options)
{
    Reader r;
    r.data = reinterpret_cast<const std::uint8_t*>(bytes.data());
    r.size = bytes.size();
    r.name = name;
    r.options = &options;
    try {
        return r.run();
    } catch (const ParseError& e) {
        Error err;
        err.code = e.code;
        err.message = e.message;
        err.offset = e.offset;
        return err;
    } catch (const std::bad_alloc&) {
        return makeError(ErrorCode::Io, name + ": not enough memory to read the file");
    } catch (const std::length_error&) {
        return makeError(ErrorCode::Io, name + ": not enough memory to read the file");
    }
}

} // namespace trajfill::io::c3d
