// SPDX-License-Identifier: GPL-3.0-or-later
// C3D writer. Output is always Intel (little-endian IEEE) float storage: every processor type
// and storage reads back without loss (int16 values are exact in float) and filled samples
// never overflow a 16-bit range. Parameters of the source file are kept in their order with
// their values; only those describing what changed are rewritten.
#include "io/c3d/c3d_internal.h"
#include "io/c3d/c3d_memory.h"
#include "io/c3d/c3d_numbers.h"
#include "io/c3d/c3d_params.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <thread>

namespace trajfill::io::c3d {

namespace {

constexpr std::size_t kBlock = 512;

std::string escape(const std::string& s, bool inParams)
{
    std::string out;
    for (char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '%' || (inParams && (c == ';' || c == '=')) || u < 0x20) {
            char buf[4];
            std::snprintf(buf, sizeof buf, "%%%02X", u);
            out += buf;
        } else {
            out.push_back(c);
        }
    }
    return out;
}

bool sameEvents(const std::vector<Event>& a, const std::vector<Event>& b)
{
    if (a.size() != b.size())
        return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (a[i].label != b[i].label || a[i].context != b[i].context || a[i].subject != b[i].subject
            || a[i].description != b[i].description)
            return false;
        if (std::fabs(a[i].time - b[i].time) > 1e-6)
            return false;
    }
    return true;
}

/// Serialise the parameter section (Intel, processor byte 84) starting at a block boundary.
std::vector<std::uint8_t> serializeParameters(const Items& items, Error* error)
{
    std::vector<std::uint8_t> out { 1, 0x50, 0, 84 };
    for (std::size_t i = 0; i < items.size(); ++i) {
        const Item& it = items[i];
        std::string nm = it.name.substr(0, 127);
        if (nm.empty())
            nm = "UNNAMED";
        const std::size_t start = out.size();
        const auto len = static_cast<int>(nm.size());
        out.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(it.locked ? -len : len)));
        const int gid = std::clamp(it.groupId, 1, 127);
        out.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(it.isGroup ? -gid : gid)));
        out.insert(out.end(), nm.begin(), nm.end());
        const std::size_t offPos = out.size();
        out.push_back(0);
        out.push_back(0);
        if (!it.isGroup) {
            out.push_back(static_cast<std::uint8_t>(it.type));
            out.push_back(static_cast<std::uint8_t>(it.dims.size()));
            out.insert(out.end(), it.dims.begin(), it.dims.end());
            out.insert(out.end(), it.data.begin(), it.data.end());
        }
        const std::string d = it.description.substr(0, 255);
        out.push_back(static_cast<std::uint8_t>(d.size()));
        out.insert(out.end(), d.begin(), d.end());
        const std::size_t next = out.size() - offPos;
        if (next > 32767) {
            if (error)
                *error = makeError(ErrorCode::InvalidArgument,
                    "parameter " + nm + " is too large for a C3D parameter (" + std::to_string(next) + " bytes)");
            return {};
        }
        // The last item says "no more" with offset 0; the others point at the next item.
        storeI16(out.data() + offPos, i + 1 < items.size() ? static_cast<std::int16_t>(next) : 0);
        (void)start;
    }
    // A zero name length after the last item too, for readers that look for it.
    out.push_back(0);
    out.push_back(0);
    const std::size_t blocks = (out.size() + kBlock - 1) / kBlock;
    out.resize(blocks * kBlock, 0);
    out[2] = static_cast<std::uint8_t>(std::min<std::size_t>(blocks, 255));
    return out;
}

} // namespace

Status writeC3d(const Trial& trial, std::vector<std::byte>& out, const WriteOptions& options)
{
    out.clear();
    return writeC3d(
        trial,
        [&out](std::span<const std::byte> piece) -> Status {
            try {
                out.insert(out.end(), piece.begin(), piece.end());
            } catch (const std::bad_alloc&) {
                return makeError(ErrorCode::Io, "not enough memory for the C3D's bytes");
            }
            return Ok {};
        },
        options);
}

Status writeC3d(const Trial& trial, const TrialFormat::ByteSink& sink, const WriteOptions& options)
{
    const C3dMeta* meta = trial.c3d ? &*trial.c3d : nullptr;
    Items items = meta ? meta->items : Items {};
    ParamEditor ed(items);

    const std::size_t nMarkers = trial.markers.size();
    const std::size_t nFrames = trial.frameCount();
    for (const auto& m : trial.markers) {
        const auto& t = m.traj;
        if (t.valid.size() != nFrames || t.x.size() != nFrames || t.y.size() != nFrames || t.z.size() != nFrames)
            return makeError(ErrorCode::InvalidArgument,
                "marker " + m.label + " has " + std::to_string(t.valid.size()) + " frames, the trial "
                    + std::to_string(nFrames));
    }
    if (nMarkers > 65535)
        return makeError(ErrorCode::InvalidArgument, "C3D holds at most 65535 points");

    const double rate = trial.frameRate > 0 && std::isfinite(trial.frameRate) ? trial.frameRate : 0.0;
    // Frame numbers: C3D holds 0..65535 in the header and up to 2^32-1 in TRIAL:ACTUAL_START_FIELD /
    // ACTUAL_END_FIELD (two unsigned 16-bit words each). A trial outside that range (a TRC starting
    // at frame -5, a first frame of 5e9) is written whole, numbered from 1, with its own first frame
    // in TRAJFILL:FIRST_FRAME (TrajFill restores it on reading; other software sees frames 1..N).
    constexpr std::int64_t kMaxFrameNumber = 4294967295LL;
    if (nFrames > static_cast<std::size_t>(kMaxFrameNumber))
        return makeError(ErrorCode::InvalidArgument,
            "C3D holds at most " + std::to_string(kMaxFrameNumber) + " frames; the trial has "
                + std::to_string(nFrames));
    std::int64_t first = trial.firstFrame;
    const bool renumbered =
        first < 0 || first > kMaxFrameNumber - std::max<std::int64_t>(0, static_cast<std::int64_t>(nFrames) - 1);
    if (renumbered) {
        if (options.warnings)
            options.warnings->push_back("C3D cannot number frames from " + std::to_string(trial.firstFrame) + "; the "
                + std::to_string(nFrames) + " frames are written numbered from 1, the first frame "
                + std::to_string(trial.firstFrame) + " kept in TRAJFILL:FIRST_FRAME (TrajFill restores it on reading)");
        first = 1;
    }
    const std::int64_t last = first + static_cast<std::int64_t>(nFrames) - 1;
    const float absScale =
        meta && meta->pointScale != 0.0f && std::isfinite(meta->pointScale) ? std::fabs(meta->pointScale) : 1.0f;
    const float scale = -absScale;

    // --- analog: bit for bit from the source when it still fits the frames, else re-encoded
    enum class AnalogMode { None, Raw, Encoded } analogMode = AnalogMode::None;
    std::size_t nc = trial.analog.channelCount();
    std::size_t spf = static_cast<std::size_t>(std::max(0, trial.analog.samplesPerFrame));
    bool rawUnsigned = false;
    if (meta && meta->analogChannels > 0 && meta->frames == static_cast<std::int64_t>(nFrames)
        && static_cast<std::size_t>(meta->analogChannels) == nc
        && meta->analogRaw.size()
            == nFrames * static_cast<std::size_t>(meta->analogChannels)
                * static_cast<std::size_t>(meta->analogSamplesPerFrame)
                * static_cast<std::size_t>(meta->analogWordSize)) {
        analogMode = AnalogMode::Raw;
        spf = static_cast<std::size_t>(meta->analogSamplesPerFrame);
        rawUnsigned = sameName(firstString(findParam(items, "ANALOG", "FORMAT")), "UNSIGNED");
    } else if (nc > 0 && spf > 0) {
        for (const auto& ch : trial.analog.channels)
            if (ch.size() != nFrames * spf)
                return makeError(ErrorCode::InvalidArgument,
                    "analog channel has " + std::to_string(ch.size()) + " samples, expected "
                        + std::to_string(nFrames * spf));
        if (trial.analog.channels.size() != nc)
            return makeError(ErrorCode::InvalidArgument,
                "analog data has " + std::to_string(trial.analog.channels.size()) + " channels but "
                    + std::to_string(nc) + " labels");
        analogMode = AnalogMode::Encoded;
    } else {
        nc = 0;
        spf = 0;
    }

    // --- POINT
    ed.ensureGroup("POINT", "3-D point parameters");
    ed.setNumber("POINT", "USED", static_cast<double>(nMarkers), 2);
    ed.setNumber("POINT", "SCALE", scale, 4);
    ed.setNumber("POINT", "RATE", rate, 4);
    ed.setNumber("POINT", "DATA_START", 0, 2); // patched below
    ed.setNumber("POINT", "FRAMES", static_cast<double>(std::min<std::size_t>(nFrames, 65535)), 2);
    if (nFrames > 65535 || findParam(items, "POINT", "LONG_FRAMES"))
        ed.setFloats("POINT", "LONG_FRAMES", { static_cast<float>(nFrames) }, { 1 });
    {
        std::vector<std::string> labels, descriptions;
        bool anyDescription = false;
        for (const auto& m : trial.markers) {
            labels.push_back(m.label);
            descriptions.push_back(m.description);
            anyDescription = anyDescription || !m.description.empty();
        }
        ed.setStringList("POINT", "LABELS", labels, {}, true);
        if (anyDescription || findParam(items, "POINT", "DESCRIPTIONS"))
            ed.setStringList("POINT", "DESCRIPTIONS", descriptions, {}, true);
        ed.setString("POINT", "UNITS", trial.units.empty() ? std::string("mm") : trial.units);
    }

    // --- ANALOG
    ed.ensureGroup("ANALOG", "Analog data parameters");
    ed.setNumber("ANALOG", "USED", static_cast<double>(nc), 2);
    if (analogMode == AnalogMode::Encoded) {
        const double aRate = trial.analog.rate > 0 ? trial.analog.rate : rate * static_cast<double>(spf);
        ed.setNumber("ANALOG", "RATE", aRate, 4);
        ed.setStringList("ANALOG", "LABELS", trial.analog.labels);
        std::vector<std::string> units = trial.analog.units;
        units.resize(nc);
        ed.setStringList("ANALOG", "UNITS", units);
        // Values are written as physical floats: scale 1, offset 0, general scale 1.
        for (const char* base : { "SCALE", "OFFSET" })
            for (int i = 1; i < 100; ++i) {
                const std::string n = std::string(base) + (i == 1 ? "" : std::to_string(i));
                if (!findParam(items, "ANALOG", n))
                    break;
                ed.remove("ANALOG", n);
            }
        for (std::size_t b = 0, k = 0; b < nc; b += 255, ++k) {
            const std::size_t e = std::min(nc, b + 255);
            const std::string suffix = k == 0 ? "" : std::to_string(k + 1);
            ed.setFloats("ANALOG", "SCALE" + suffix, std::vector<float>(e - b, 1.0f));
            ed.setInts("ANALOG", "OFFSET" + suffix, std::vector<std::int16_t>(e - b, 0));
        }
        ed.setFloats("ANALOG", "GEN_SCALE", { 1.0f }, { 1 });
        ed.remove("ANALOG", "FORMAT");
    } else if (analogMode == AnalogMode::None && !findParam(items, "ANALOG", "RATE")) {
        ed.setNumber("ANALOG", "RATE", rate, 4);
    }

    // --- TRIAL: 32-bit frame numbers for long trials
    if (last > 65535 || first > 65535 || findParam(items, "TRIAL", "ACTUAL_START_FIELD")
        || findParam(items, "TRIAL", "ACTUAL_END_FIELD")) {
        const auto split = [](std::int64_t v) {
            const auto u = static_cast<std::uint32_t>(std::max<std::int64_t>(0, v));
            return std::vector<std::int16_t> { static_cast<std::int16_t>(u & 0xFFFF),
                static_cast<std::int16_t>(u >> 16) };
        };
        ed.setInts("TRIAL", "ACTUAL_START_FIELD", split(first));
        ed.setInts("TRIAL", "ACTUAL_END_FIELD", split(std::max(first, last)));
    } else if (!meta) {
        ed.ensureGroup("TRIAL", "Trial parameters");
    }

    // --- EVENT: kept verbatim unless the events changed
    const auto oldEvents = meta ? decodeEvents(meta->items, meta->header) : std::vector<Event> {};
    const bool eventsChanged = !meta || !sameEvents(oldEvents, trial.events);
    if (eventsChanged) {
        if (trial.events.size() > 255)
            return makeError(ErrorCode::InvalidArgument, "C3D holds at most 255 events in the EVENT group");
        ed.ensureGroup("EVENT", "Event parameters");
        std::vector<std::string> labels, contexts, subjects, descriptions;
        std::vector<float> times;
        for (const auto& e : trial.events) {
            labels.push_back(e.label);
            contexts.push_back(e.context);
            subjects.push_back(e.subject);
            descriptions.push_back(e.description);
            const double minutes = std::floor(e.time / 60.0);
            times.push_back(static_cast<float>(minutes));
            times.push_back(static_cast<float>(e.time - minutes * 60.0));
        }
        ed.setNumber("EVENT", "USED", static_cast<double>(trial.events.size()), 2);
        ed.setStringList("EVENT", "CONTEXTS", contexts);
        ed.setStringList("EVENT", "LABELS", labels);
        ed.setStringList("EVENT", "DESCRIPTIONS", descriptions);
        ed.setStringList("EVENT", "SUBJECTS", subjects);
        ed.setFloats("EVENT", "TIMES", times, { 2, static_cast<std::uint8_t>(trial.events.size()) });
    }

    // --- TRAJFILL: provenance of fills, rewritten as a whole
    ed.removeGroup(kFillGroup);
    if (renumbered) {
        ed.ensureGroup(kFillGroup, "Gaps filled by TrajFill");
        ed.setString(kFillGroup, "FIRST_FRAME", std::to_string(trial.firstFrame),
            "the trial's own first frame (C3D cannot hold it; the file numbers frames from 1)");
    }
    if (!trial.fills.empty()) {
        ed.ensureGroup(kFillGroup, "Gaps filled by TrajFill");
        std::vector<std::string> markers, ranges, methods, params, notes, errors;
        bool anyEstimate = false;
        for (const auto& r : trial.fills) {
            char est[64] = "";
            if (r.estimateTests > 0) {
                std::snprintf(
                    est, sizeof est, "%.3f %.3f %d", r.estimatedErrorMm, r.estimatedErrorSdMm, r.estimateTests);
                anyEstimate = true;
            }
            errors.emplace_back(est);
            markers.push_back(r.marker);
            ranges.push_back(std::to_string(first + r.range.begin) + "-" + std::to_string(first + r.range.end - 1));
            methods.push_back(r.method);
            std::string p;
            for (const auto& [k, v] : r.params) {
                if (!p.empty())
                    p += ';';
                p += escape(k, true) + "=" + escape(v, true);
            }
            params.push_back(p);
            notes.push_back(escape(r.note, false));
        }
        ed.setNumber(kFillGroup, "USED", static_cast<double>(std::min<std::size_t>(trial.fills.size(), 32767)), 2,
            "number of fill records");
        ed.setStringList(kFillGroup, "MARKERS", markers, "marker label of each fill");
        ed.setStringList(kFillGroup, "RANGES", ranges, "first-last frame filled (file numbering)");
        ed.setStringList(kFillGroup, "METHODS", methods, "fill method id");
        ed.setStringList(kFillGroup, "PARAMS", params, "method parameters key=value;...");
        ed.setStringList(kFillGroup, "NOTES", notes, "notes");
        if (anyEstimate)
            ed.setStringList(kFillGroup, "ERRORS", errors, "estimated error: mean and SD (mm) over N test gaps");
    }

    // --- parameter section: serialise once to learn its size, then again with DATA_START
    Error err;
    std::vector<std::uint8_t> params = serializeParameters(items, &err);
    if (params.empty())
        return err;
    const std::size_t paramBlocks = params.size() / kBlock;
    const std::size_t dataStart = 2 + paramBlocks;
    if (dataStart > 65535)
        return makeError(ErrorCode::InvalidArgument, "the parameter section is too large for C3D");
    ed.setNumber("POINT", "DATA_START", static_cast<double>(dataStart), 2);
    params = serializeParameters(items, &err);
    if (params.empty())
        return err;

    // --- header
    std::vector<std::uint8_t> header(kBlock, 0);
    if (meta && meta->header.size() == kBlock)
        header = meta->header;
    header[0] = 2;
    header[1] = 0x50;
    // Words 148-149 point to a label-and-range section that is not written again.
    std::fill(header.begin() + 294, header.begin() + 298, std::uint8_t { 0 });
    const auto clampU16 = [](std::int64_t v) {
        return static_cast<std::uint16_t>(std::clamp<std::int64_t>(v, 0, 65535));
    };
    storeU16(header.data() + 2, clampU16(static_cast<std::int64_t>(nMarkers)));
    storeU16(header.data() + 4, clampU16(static_cast<std::int64_t>(nc * spf)));
    storeU16(header.data() + 6, clampU16(first));
    storeU16(header.data() + 8, clampU16(nFrames == 0 ? std::max<std::int64_t>(0, first - 1) : last));
    storeF32(header.data() + 12, scale);
    storeU16(header.data() + 16, static_cast<std::uint16_t>(dataStart));
    storeU16(header.data() + 18, clampU16(static_cast<std::int64_t>(spf)));
    storeF32(header.data() + 20, static_cast<float>(rate));
    if (!meta)
        storeU16(header.data() + 298, 12345); // 4-character event labels supported (none in the header)
    if (eventsChanged)
        storeU16(header.data() + 300, 0); // the EVENT group now holds the events

    // --- data
    const std::size_t pointWords = nMarkers * 4;
    const std::size_t frameBytes = (pointWords + nc * spf) * 4;
    const std::size_t dataBytes = nFrames * frameBytes;
    const std::size_t total = kBlock + params.size() + ((dataBytes + kBlock - 1) / kBlock) * kBlock;
    auto give = [&](const std::uint8_t* p, std::size_t n) {
        return sink(std::span<const std::byte>(reinterpret_cast<const std::byte*>(p), n));
    };
    if (auto st = give(header.data(), kBlock); !st)
        return st;
    if (auto st = give(params.data(), params.size()); !st)
        return st;
    // Frames are encoded into a block of about 8 MB at a time and handed on, so the file's bytes
    // never sit in memory beside the trial.
    const std::size_t blockFrames =
        std::max<std::size_t>(1, (std::size_t { 8 } << 20) / std::max<std::size_t>(1, frameBytes));
    std::vector<std::uint8_t> block;
    try {
        block.resize(std::min(nFrames, blockFrames) * frameBytes);
    } catch (const std::bad_alloc&) {
        return makeError(ErrorCode::Io, "not enough memory for a C3D of " + std::to_string(total) + " bytes");
    }
    std::uint8_t* dataOut = block.data();
    std::size_t blockStart = 0; // first frame of `block`

    // C3D stores coordinates as 32-bit floats: a valid sample beyond their range would be written
    // as infinity and read back as missing. Refused before anything is written.
    constexpr double kFloatMax = static_cast<double>(std::numeric_limits<float>::max());
    for (std::size_t m = 0; m < nMarkers; ++m) {
        const Trajectory& t = trial.markers[m].traj;
        for (std::size_t f = 0; f < nFrames; ++f)
            if (t.valid[f]
                && !(
                    std::fabs(t.x[f]) <= kFloatMax && std::fabs(t.y[f]) <= kFloatMax && std::fabs(t.z[f]) <= kFloatMax))
                return makeError(ErrorCode::InvalidArgument,
                    "marker " + trial.markers[m].label + " at frame "
                        + std::to_string(trial.firstFrame + static_cast<std::int64_t>(f))
                        + " has a coordinate C3D cannot store (beyond the 32-bit float range, or not a number)");
    }
    const double invScale = 1.0 / static_cast<double>(absScale);
    auto encodeFrames = [&](std::size_t f0, std::size_t f1) {
        constexpr std::size_t kChunk = 256;
        for (std::size_t c0 = f0; c0 < f1; c0 += kChunk) {
            const std::size_t c1 = std::min(f1, c0 + kChunk);
            for (std::size_t m = 0; m < nMarkers; ++m) {
                const Trajectory& t = trial.markers[m].traj;
                const bool hasRes = t.residual.size() == nFrames;
                const bool hasMask = t.cameraMask.size() == nFrames;
                std::uint8_t* p = dataOut + (c0 - blockStart) * frameBytes + m * 16;
                for (std::size_t f = c0; f < c1; ++f, p += frameBytes) {
                    if (t.valid[f]) {
                        storeF32(p, static_cast<float>(t.x[f]));
                        storeF32(p + 4, static_cast<float>(t.y[f]));
                        storeF32(p + 8, static_cast<float>(t.z[f]));
                        int res = 0;
                        if (hasRes && t.residual[f] > 0.0f)
                            res = static_cast<int>(std::min(255.0, std::nearbyint(t.residual[f] * invScale)));
                        const int mask = hasMask ? t.cameraMask[f] & 0x7F : 0;
                        storeF32(p + 12, static_cast<float>((mask << 8) | res));
                    } else if (hasRes && t.residual[f] >= 0.0f && t.x[f] == 0.0 && t.y[f] == 0.0 && t.z[f] == 0.0) {
                        // A marker sample read as missing because it was exactly 0,0,0 with a valid
                        // residual: written back with that residual word, as it was.
                        storeF32(p, 0.0f);
                        storeF32(p + 4, 0.0f);
                        storeF32(p + 8, 0.0f);
                        const int res = static_cast<int>(std::min(255.0, std::nearbyint(t.residual[f] * invScale)));
                        const int mask = hasMask ? t.cameraMask[f] & 0x7F : 0;
                        storeF32(p + 12, static_cast<float>((mask << 8) | res));
                    } else {
                        storeF32(p, 0.0f);
                        storeF32(p + 4, 0.0f);
                        storeF32(p + 8, 0.0f);
                        storeF32(p + 12, -1.0f);
                    }
                }
            }
            if (nc > 0) {
                const std::size_t per = nc * spf;
                for (std::size_t f = c0; f < c1; ++f) {
                    std::uint8_t* p = dataOut + (f - blockStart) * frameBytes + pointWords * 4;
                    if (analogMode == AnalogMode::Raw) {
                        const std::uint8_t* r =
                            meta->analogRaw.data() + f * per * static_cast<std::size_t>(meta->analogWordSize);
                        if (meta->analogWordSize == 4) {
                            std::memcpy(p, r, per * 4);
                        } else {
                            for (std::size_t i = 0; i < per; ++i) {
                                const std::uint16_t u = loadU16(r + 2 * i, Processor::Intel);
                                storeF32(p + 4 * i,
                                    rawUnsigned ? static_cast<float>(u)
                                                : static_cast<float>(static_cast<std::int16_t>(u)));
                            }
                        }
                    } else {
                        for (std::size_t s = 0; s < spf; ++s)
                            for (std::size_t c = 0; c < nc; ++c)
                                storeF32(p + 4 * (s * nc + c), trial.analog.channels[c][f * spf + s]);
                    }
                }
            }
        }
    };
    for (blockStart = 0; blockStart < nFrames; blockStart += blockFrames) {
        const std::size_t blockEnd = std::min(nFrames, blockStart + blockFrames);
        const std::size_t n = blockEnd - blockStart;
        if (options.progress && !options.progress(static_cast<double>(blockStart) / static_cast<double>(nFrames)))
            return makeError(ErrorCode::Cancelled, "writing cancelled");
        if (n * (nMarkers + 1) >= (1u << 18) && std::thread::hardware_concurrency() >= 2) {
            const std::size_t half = blockStart + n / 2;
            std::thread other([&] { encodeFrames(half, blockEnd); });
            encodeFrames(blockStart, half);
            other.join();
        } else {
            encodeFrames(blockStart, blockEnd);
        }
        if (auto st = give(block.data(), n * frameBytes); !st)
            return st;
    }
    // The data section ends on a 512-byte block boundary.
    const std::size_t pad = total - kBlock - params.size() - dataBytes;
    if (pad > 0) {
        const std::vector<std::uint8_t> zeros(pad, 0);
        if (auto st = give(zeros.data(), pad); !st)
            return st;
    }
    if (options.progress)
        (void)options.progress(1.0);
    return Ok {};
}

} // namespace trajfill::io::c3d
