// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/formats_private.h"

#include <trajfill/model/roles.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>
#include <dirent.h>
#include <fcntl.h>
#include <filesystem>
#include <random>
#include <string_view>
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
constexpr std::size_t kStreamedMapping = std::size_t { 16 } << 20;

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

namespace {

/// What the sniffers see of a file: its first 4 KiB, extended to the end of the line they end in
/// and then by kSniffExtraLines more whole lines, so that a header line of a wide trial (a TRC,
/// Mokka or CSV marker-names line of thousands of markers) and the lines after it are seen whole,
/// never cut. Bounded by kSniffMaxBytes (binary files have few line ends).
constexpr std::size_t kSniffMinBytes = 4096;
constexpr std::size_t kSniffExtraLines = 4;
constexpr std::size_t kSniffMaxBytes = std::size_t { 32 } << 20;

std::span<const std::byte> sniffHead(std::span<const std::byte> bytes)
{
    const std::size_t limit = std::min(bytes.size(), kSniffMaxBytes);
    if (limit <= kSniffMinBytes)
        return bytes.first(limit);
    const char* data = reinterpret_cast<const char*>(bytes.data());
    std::size_t pos = kSniffMinBytes;
    for (std::size_t line = 0; line <= kSniffExtraLines && pos < limit; ++line) {
        while (pos < limit && data[pos] != '\n' && data[pos] != '\r')
            ++pos;
        if (pos >= limit)
            return bytes.first(limit);
        pos += (data[pos] == '\r' && pos + 1 < limit && data[pos + 1] == '\n') ? 2 : 1;
    }
    return bytes.first(std::min(pos, limit));
}

} // namespace

const TrialFormat* FormatRegistry::detect(std::span<const std::byte> bytes, const std::string& name) const
{
    const std::string ext = lowerExtension(name);
    const std::span<const std::byte> head = sniffHead(bytes);
    const TrialFormat* best = nullptr;
    int bestScore = 0;
    for (const auto& f : m_formats) {
        if (!f->canRead())
            continue;
        int score = f->sniff(head);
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
    if (ext == "tsv")
        return find("qtm-tsv");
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
    registry.add(makeQtmTsvFormat());
    registry.add(makeMotiveCsvFormat());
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
            name
                + ": not a file TrajFill can read (not C3D, TRC, Mokka text, Nexus CSV, numeric CSV, Qualisys QTM TSV "
                  "or OptiTrack Motive CSV)");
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

namespace {

// Temporary files being written, for the signal handler: fixed slots (no allocation, no locks), each
// 0 free, 1 being filled in, 2 holding a path the handler may unlink.
constexpr std::size_t kTempSlots = 32;
constexpr std::size_t kTempPathMax = 4096;
struct TempSlot
{
    std::atomic<int> state { 0 };
    char path[kTempPathMax] {};
};
TempSlot g_tempSlots[kTempSlots];
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

/// Registers a temporary file's path for removeTempFilesBeingWritten for as long as it lives.
class TempFileGuard
{
public:
    explicit TempFileGuard(std::string path)
        : m_path(std::move(path))
    {
        if (m_path.size() >= kTempPathMax)
            return; // not removed on a signal, but still on every error path and by the stale sweep
        for (std::size_t i = 0; i < kTempSlots; ++i) {
            int expected = 0;
            if (g_tempSlots[i].state.compare_exchange_strong(expected, 1)) {
                std::memcpy(g_tempSlots[i].path, m_path.c_str(), m_path.size() + 1);
                g_tempSlots[i].state.store(2);
                m_slot = static_cast<int>(i);
                return;
            }
        }
    }
    TempFileGuard(const TempFileGuard&) = delete;
    TempFileGuard& operator=(const TempFileGuard&) = delete;
    /// Removes the file unless it was renamed into place (kept()).
    ~TempFileGuard()
    {
        if (!m_kept)
            ::unlink(m_path.c_str());
        if (m_slot >= 0)
            g_tempSlots[m_slot].state.store(0);
    }
    void kept() { m_kept = true; }
    const std::string& path() const { return m_path; }

private:
    std::string m_path;
    int m_slot = -1;
    bool m_kept = false;
};

extern "C" void trajfillTempFileSignalHandler(int sig)
{
    const int savedErrno = errno;
    removeTempFilesBeingWritten();
    errno = savedErrno;
    ::signal(sig, SIG_DFL);
    ::raise(sig); // delivered with the default action once this handler returns
}

/// ".NAME.trajfill-DIGITS.tmp"
bool isOurTempName(const char* name)
{
    const std::string_view n(name);
    constexpr std::string_view suffix = ".tmp";
    if (n.size() < 2 || n[0] != '.' || n.size() <= suffix.size() || n.substr(n.size() - suffix.size()) != suffix)
        return false;
    const std::string_view stem = n.substr(0, n.size() - suffix.size());
    const auto at = stem.rfind(kTempFileMarker);
    if (at == std::string_view::npos || at < 2)
        return false;
    const std::string_view digits = stem.substr(at + std::strlen(kTempFileMarker));
    return !digits.empty() && std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string describeNode(mode_t mode)
{
    if (S_ISLNK(mode))
        return "a symbolic link";
    if (S_ISFIFO(mode))
        return "a FIFO (named pipe)";
    if (S_ISCHR(mode))
        return "a character device";
    if (S_ISBLK(mode))
        return "a block device";
    if (S_ISSOCK(mode))
        return "a socket";
    if (S_ISDIR(mode))
        return "a folder";
    return "not a regular file";
}

/// Hands every piece to fd; the error names `path`.
Status writeAll(int fd, const std::string& path, std::span<const std::byte> piece, const char* untouched)
{
    const std::byte* p = piece.data();
    std::size_t left = piece.size();
    while (left > 0) {
        const ssize_t w = ::write(fd, p, left);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return makeError(ErrorCode::Io, path + ": writing failed (" + std::strerror(errno) + ")" + untouched);
        }
        p += w;
        left -= static_cast<std::size_t>(w);
    }
    return Ok {};
}

/// --force on a FIFO or device: written in place, as `cat > path` would.
Status writeInPlace(const std::string& path, const std::function<Status(const TrialFormat::ByteSink&)>& produce)
{
    const int fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
        return makeError(ErrorCode::Io, path + ": cannot open for writing: " + std::strerror(errno));
    auto st = produce([&](std::span<const std::byte> piece) { return writeAll(fd, path, piece, ""); });
    if (::close(fd) != 0 && st)
        return makeError(ErrorCode::Io, path + ": writing failed (" + std::strerror(errno) + ")");
    return st;
}

} // namespace

void removeTempFilesBeingWritten() noexcept
{
    for (auto& slot : g_tempSlots)
        if (slot.state.load() == 2)
            ::unlink(slot.path);
}

void installTempFileCleanupOnSignals()
{
    for (const int sig : { SIGINT, SIGTERM, SIGHUP }) {
        struct sigaction old
        {
        };
        if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL)
            continue; // ignored (nohup) or handled by the program itself: left alone
        struct sigaction sa
        {
        };
        sa.sa_handler = trajfillTempFileSignalHandler;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = 0;
        ::sigaction(sig, &sa, nullptr);
    }
}

std::size_t removeStaleTempFiles(const std::string& dir, int minAgeSeconds)
{
    DIR* d = ::opendir(dir.c_str());
    if (!d)
        return 0;
    const std::time_t now = std::time(nullptr);
    std::size_t removed = 0;
    while (const dirent* e = ::readdir(d)) {
        if (!isOurTempName(e->d_name))
            continue;
        struct stat st
        {
        };
        if (::fstatat(::dirfd(d), e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0)
            continue;
        // Only regular files of this user untouched for the whole age: a write under way updates its
        // file's time with every block, a killed one no longer does.
        if (!S_ISREG(st.st_mode) || st.st_uid != ::geteuid() || now - st.st_mtime < minAgeSeconds)
            continue;
        if (::unlinkat(::dirfd(d), e->d_name, 0) == 0)
            ++removed;
    }
    ::closedir(d);
    return removed;
}

Status writeFileAtomic(const std::string& path, std::span<const std::byte> bytes, bool force)
{
    return writeFileAtomic(
        path, [bytes](const TrialFormat::ByteSink& sink) { return sink(bytes); }, force);
}

Status writeFileAtomic(
    const std::string& path, const std::function<Status(const TrialFormat::ByteSink&)>& produce, bool force)
{
    namespace fs = std::filesystem;
    struct stat node
    {
    };
    if (::lstat(path.c_str(), &node) == 0 && !S_ISREG(node.st_mode)) {
        if (S_ISDIR(node.st_mode))
            return makeError(ErrorCode::Io, path + ": is a folder; give a file name to write");
        if (!force)
            return makeError(ErrorCode::Io,
                path + ": is " + describeNode(node.st_mode)
                    + ", not a regular file; not written (--force writes to what it names)");
        if (S_ISLNK(node.st_mode)) {
            std::error_code ec;
            const fs::path target = fs::weakly_canonical(fs::path(path), ec);
            if (ec)
                return makeError(ErrorCode::Io, path + ": cannot follow the symbolic link: " + ec.message());
            return writeFileAtomic(target.string(), produce, true);
        }
        return writeInPlace(path, produce);
    }

    const fs::path target(path);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    removeStaleTempFiles(dir.string());
    std::random_device rd;
    int fd = -1;
    std::string tmp;
    // SIGINT, SIGTERM and SIGHUP wait until the new file is registered for removal: one arriving
    // between its creation and its registration would leave it behind.
    sigset_t cleanupSignals;
    sigset_t previousMask;
    sigemptyset(&cleanupSignals);
    for (const int sig : { SIGINT, SIGTERM, SIGHUP })
        sigaddset(&cleanupSignals, sig);
    ::pthread_sigmask(SIG_BLOCK, &cleanupSignals, &previousMask);
    for (int attempt = 0; attempt < 8 && fd < 0; ++attempt) {
        std::string tmpName(".");
        tmpName += target.filename().string();
        tmpName += kTempFileMarker;
        tmpName += std::to_string(rd() % 1000000);
        tmpName += ".tmp";
        tmp = (dir / tmpName).string();
        fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
        if (fd < 0 && errno != EEXIST)
            break;
    }
    if (fd < 0) {
        const int openErrno = errno;
        ::pthread_sigmask(SIG_SETMASK, &previousMask, nullptr);
        return makeError(ErrorCode::Io,
            path + ": cannot create a temporary file in " + dir.string() + ": " + std::strerror(openErrno));
    }
    // From here on the temporary file is removed on every way out but the final rename (an error, an
    // exception from `produce`, a signal once installTempFileCleanupOnSignals ran).
    TempFileGuard guard(tmp);
    ::pthread_sigmask(SIG_SETMASK, &previousMask, nullptr);
    struct FdCloser
    {
        int& fd;
        ~FdCloser()
        {
            if (fd >= 0)
                ::close(fd);
        }
    } closer { fd };
    // Keep the target's permissions when replacing it.
    struct stat st
    {
    };
    if (::stat(path.c_str(), &st) == 0)
        ::fchmod(fd, st.st_mode & 07777);
    constexpr const char* untouched = "; the existing file was not touched";
    auto sink = [&](std::span<const std::byte> piece) { return writeAll(fd, path, piece, untouched); };
    if (auto produced = produce(sink); !produced)
        return produced;
    const bool synced = ::fsync(fd) == 0;
    const int closed = ::close(fd);
    fd = -1;
    if (!synced || closed != 0)
        return makeError(ErrorCode::Io, path + ": writing failed (" + std::strerror(errno) + ")" + untouched);
    if (::rename(tmp.c_str(), path.c_str()) != 0)
        return makeError(ErrorCode::Io, path + ": cannot replace the file (" + std::strerror(errno) + ")" + untouched);
    guard.kept();
    return Ok {};
}

Status writeTrialFile(
    const Trial& trial, const std::string& path, const std::string& formatId, const WriteOptions& options)
{
    const TrialFormat* format =
        formatId.empty() ? builtinFormats().writerForPath(path) : builtinFormats().find(formatId);
    if (!format)
        return makeError(ErrorCode::InvalidArgument,
            path + ": cannot tell which format to write; use .c3d, .trc, .txt, .csv or .tsv, or name the format");
    if (!format->canWrite())
        return makeError(ErrorCode::Unsupported, path + ": " + format->displayName() + " cannot be written");
    WriteOptions named = options;
    if (named.fileName.empty())
        named.fileName = std::filesystem::path(path).filename().string();
    // The file is streamed into the temporary file as it is encoded, so a long trial is not held
    // in memory a second time as its file's bytes.
    return writeFileAtomic(
        path,
        [&](const TrialFormat::ByteSink& sink) -> Status {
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
        },
        options.force);
}

} // namespace trajfill
