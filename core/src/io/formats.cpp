// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/formats_private.h"

#include <trajfill/model/roles.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <random>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace trajfill {

namespace {

std::string lowerExtension(const std::string& name)
{
    const auto dot = name.find_last_of('.');
    const auto slash = name.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
        return {};
    std::string ext = name.substr(dot + 1);
    std::transform(
        ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

/// A read-only memory map of a whole file (empty files map to an empty span).
/// Files from this size on are mapped without reading them in first (see MappedFile::release).
constexpr std::size_t kStreamedMapping = std::size_t { 64 } << 20;

class MappedFile
{
public:
    ~MappedFile()
    {
        if (m_data && m_size)
            ::munmap(m_data, m_size);
        if (m_fd >= 0)
            ::close(m_fd);
    }

    Status open(const std::string& path)
    {
        m_fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (m_fd < 0)
            return makeError(ErrorCode::Io, path + ": cannot open: " + std::strerror(errno));
        struct stat st
        {
        };
        if (::fstat(m_fd, &st) != 0)
            return makeError(ErrorCode::Io, path + ": cannot stat: " + std::strerror(errno));
        if (S_ISDIR(st.st_mode))
            return makeError(ErrorCode::Io, path + ": is a folder, not a file");
        m_size = static_cast<std::size_t>(st.st_size);
        if (m_size == 0)
            return Ok {};
        // Small files are read in at once; a large one faults in as it is decoded, so that the
        // reader can drop the pages behind it (release) and the file never sits whole beside the trial.
        const int populate = m_size < kStreamedMapping ? MAP_POPULATE : 0;
        void* p = ::mmap(nullptr, m_size, PROT_READ, MAP_PRIVATE | populate, m_fd, 0);
        if (p == MAP_FAILED) {
            m_size = 0;
            return makeError(ErrorCode::Io, path + ": cannot map into memory: " + std::strerror(errno));
        }
        ::madvise(p, m_size, MADV_SEQUENTIAL);
        m_data = p;
        return Ok {};
    }

    std::span<const std::byte> bytes() const { return { static_cast<const std::byte*>(m_data), m_size }; }

    bool streamed() const { return m_size >= kStreamedMapping; }

    /// Drop the pages wholly inside [offset, offset + length); reading them again faults them back in
    /// from the file (a private read-only mapping, never written).
    void release(std::size_t offset, std::size_t length) const
    {
        constexpr std::size_t kPage = 4096;
        if (!m_data || offset >= m_size)
            return;
        const std::size_t end = std::min(m_size, offset + length) & ~(kPage - 1);
        const std::size_t begin = (offset + kPage - 1) & ~(kPage - 1);
        if (end > begin)
            ::madvise(static_cast<std::byte*>(m_data) + begin, end - begin, MADV_DONTNEED);
    }

private:
    int m_fd = -1;
    void* m_data = nullptr;
    std::size_t m_size = 0;
};

} // namespace

void FormatRegistry::add(std::unique_ptr<TrialFormat> format)
{
    m_formats.push_back(std::move(format));
}

const TrialFormat* FormatRegistry::find(const std::string& id) const
{
    for (const auto& f : m_formats)
        if (f->id() == id)
            return f.get();
    return nullptr;
}

const TrialFormat* FormatRegistry::detect(std::span<const std::byte> head, const std::string& name) const
{
    const std::string ext = lowerExtension(name);
    const TrialFormat* best = nullptr;
    int bestScore = 0;
    for (const auto& f : m_formats) {
        if (!f->canRead())
            continue;
        int score = f->sniff(head.first(std::min<std::size_t>(head.size(), 4096)));
        // The extension breaks ties between formats whose content looks alike.
        const auto exts = f->extensions();
        if (score > 0 && std::find(exts.begin(), exts.end(), ext) != exts.end())
            score += 5;
        if (score > bestScore) {
            bestScore = score;
            best = f.get();
        }
    }
    return best;
}

const TrialFormat* FormatRegistry::writerForPath(const std::string& path) const
{
    const std::string ext = lowerExtension(path);
    if (ext == "txt" || ext == "csv")
        return find("mokka");
    for (const auto& f : m_formats) {
        if (!f->canWrite())
            continue;
        const auto exts = f->extensions();
        if (std::find(exts.begin(), exts.end(), ext) != exts.end())
            return f.get();
    }
    return nullptr;
}

void registerBuiltinFormats(FormatRegistry& registry)
{
    registry.add(makeC3dFormat());
    registry.add(makeTrcFormat());
    registry.add(makeMokkaFormat());
    registry.add(makeNexusCsvFormat());
    registry.add(makeCsvFormat());
}

const FormatRegistry& builtinFormats()
{
    static const FormatRegistry registry = [] {
        FormatRegistry r;
        registerBuiltinFormats(r);
        return r;
    }();
    return registry;
}

Result<ReadOutcome> readTrialBytes(
    std::span<const std::byte> bytes, const std::string& name, const ReadOptions& options)
{
    if (bytes.empty())
        return makeError(ErrorCode::Truncated, name + ": the file is empty (0 bytes)");
    const TrialFormat* format = builtinFormats().detect(bytes, name);
    if (!format)
        return makeError(ErrorCode::UnknownFormat,
            name + ": not a file TrajFill can read (not C3D, TRC, Mokka text, Nexus CSV or numeric CSV)");
    auto r = format->read(bytes, name, options);
    if (r) {
        r->trial.source.format = format->id();
        assignPointRoles(r->trial);
    }
    return r;
}

Result<ReadOutcome> readTrialFile(const std::string& path, const ReadOptions& options)
{
    MappedFile file;
    if (auto st = file.open(path); !st)
        return st.error();
    ReadOptions o = options;
    if (file.streamed() && !o.inputDone)
        o.inputDone = [&file](std::size_t offset, std::size_t length) { file.release(offset, length); };
    auto r = readTrialBytes(file.bytes(), path, o);
    if (r)
        r->trial.source.path = path;
    return r;
}

Status writeFileAtomic(const std::string& path, std::span<const std::byte> bytes)
{
    return writeFileAtomic(path, [bytes](const TrialFormat::ByteSink& sink) { return sink(bytes); });
}

Status writeFileAtomic(const std::string& path, const std::function<Status(const TrialFormat::ByteSink&)>& produce)
{
    namespace fs = std::filesystem;
    const fs::path target(path);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::random_device rd;
    std::string tmpName(".");
    tmpName += target.filename().string();
    tmpName += ".trajfill-";
    tmpName += std::to_string(rd() % 1000000);
    tmpName += ".tmp";
    const fs::path tmp = dir / tmpName;

    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0)
        return makeError(
            ErrorCode::Io, path + ": cannot create a temporary file in " + dir.string() + ": " + std::strerror(errno));
    // Keep the target's permissions when replacing it.
    struct stat st
    {
    };
    if (::stat(path.c_str(), &st) == 0)
        ::fchmod(fd, st.st_mode & 07777);
    auto sink = [&](std::span<const std::byte> piece) -> Status {
        const std::byte* p = piece.data();
        std::size_t left = piece.size();
        while (left > 0) {
            const ssize_t w = ::write(fd, p, left);
            if (w < 0) {
                if (errno == EINTR)
                    continue;
                return makeError(ErrorCode::Io,
                    path + ": writing failed (" + std::strerror(errno) + "); the existing file was not touched");
            }
            p += w;
            left -= static_cast<std::size_t>(w);
        }
        return Ok {};
    };
    if (auto produced = produce(sink); !produced) {
        ::close(fd);
        ::unlink(tmp.c_str());
        return produced;
    }
    if (::fsync(fd) != 0 || ::close(fd) != 0) {
        const std::string why = std::strerror(errno);
        ::unlink(tmp.c_str());
        return makeError(ErrorCode::Io, path + ": writing failed (" + why + "); the existing file was not touched");
    }
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        ::unlink(tmp.c_str());
        return makeError(
            ErrorCode::Io, path + ": cannot replace the file (" + why + "); the existing file was not touched");
    }
    return Ok {};
}

Status writeTrialFile(
    const Trial& trial, const std::string& path, const std::string& formatId, const WriteOptions& options)
{
    const TrialFormat* format =
        formatId.empty() ? builtinFormats().writerForPath(path) : builtinFormats().find(formatId);
    if (!format)
        return makeError(ErrorCode::InvalidArgument,
            path + ": cannot tell which format to write; use .c3d, .trc, .txt or .csv, or name the format");
    if (!format->canWrite())
        return makeError(ErrorCode::Unsupported, path + ": " + format->displayName() + " cannot be written");
    WriteOptions named = options;
    if (named.fileName.empty())
        named.fileName = std::filesystem::path(path).filename().string();
    // The file is streamed into the temporary file as it is encoded, so a long trial is not held
    // in memory a second time as its file's bytes.
    return writeFileAtomic(path, [&](const TrialFormat::ByteSink& sink) -> Status {
        bool sinkFailed = false;
        auto st = format->writeTo(
            trial,
            [&](std::span<const std::byte> piece) {
                auto r = sink(piece);
                sinkFailed = sinkFailed || !r;
                return r;
            },
            named);
        if (!st && !sinkFailed) {
            Error e = st.error();
            e.message = path + ": " + e.message;
            return e;
        }
        return st;
    });
}

} // namespace trajfill
