// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/trial.h>
#include <trajfill/util/result.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace trajfill {

struct ReadOptions
{
    /// Called with progress in [0,1]; return false to cancel (the reader then fails with Cancelled).
    std::function<bool(double)> progress;
    /// Called with byte ranges [offset, offset + length) of the input the reader is done with, so
    /// the pages of a mapped file can be dropped while a long trial is decoded (readTrialFile does).
    /// Only for input that can be read again after being dropped, such as a file mapping.
    std::function<void(std::size_t offset, std::size_t length)> inputDone;
};

/// A trial plus the warnings a reader had (recoveries it made, disagreements it resolved).
struct ReadOutcome
{
    Trial trial;
    std::vector<std::string> warnings;
};

enum class MissingStyle { Empty, Zero };

/// WriteOptions::precision meaning "every coordinate as the shortest text that reads back to the
/// same value" (samples from a C3D file: to the same float), so a file round-trips losslessly.
inline constexpr int kExactPrecision = 0;

struct WriteOptions
{
    std::string separator = ","; ///< text formats
    MissingStyle missing = MissingStyle::Empty;
    /// Significant digits of the coordinates in every text format (TRC, Mokka text, CSV), 1 to 17,
    /// or kExactPrecision (0 or less). The default is exact, so a write never loses data unless asked;
    /// Mokka itself writes 6. TRC keeps fixed notation (no exponent) at any precision. The Time column
    /// of TRC and CSV is always exact; Mokka text writes every number, times too, at this precision.
    int precision = kExactPrecision;
    /// The name of the file being written, for formats whose header names it (TRC's PathFileType
    /// line). writeTrialFile sets it from the path it writes; empty: named after the source file.
    std::string fileName;
    std::function<bool(double)> progress;
    /// Write over a symlink, FIFO or device node (see writeFileAtomic's `force`); refused otherwise.
    bool force = false;
    /// Where a writer says what it had to change to write the trial (e.g. C3D renumbering frames that
    /// start below 0); nullptr: not collected. The trial itself is never changed.
    std::vector<std::string>* warnings = nullptr;
};

/// A file format TrajFill reads and/or writes. Readers parse from memory, never from a path.
class TrialFormat
{
public:
    virtual ~TrialFormat() = default;
    virtual std::string id() const = 0; ///< "c3d", "trc", "mokka", "nexus-csv", "csv"
    virtual std::string displayName() const = 0; ///< "C3D", "TRC (OpenSim / Motion Analysis)"
    virtual std::vector<std::string> extensions() const = 0; ///< lower case, no dot
    virtual bool canRead() const { return true; }
    virtual bool canWrite() const { return false; }
    /// Confidence 0..100 that these first bytes (up to 4 KiB) are this format.
    virtual int sniff(std::span<const std::byte> head) const = 0;
    /// Parse a whole file held in memory. `name` is used in messages only.
    virtual Result<ReadOutcome> read(
        std::span<const std::byte> bytes, const std::string& name, const ReadOptions& options) const = 0;
    /// Serialise a trial. Called by writeTrialFile, which handles temp file + rename.
    virtual Status write(const Trial& trial, std::vector<std::byte>& out, const WriteOptions& options) const
    {
        (void)trial;
        (void)out;
        (void)options;
        return makeError(ErrorCode::Unsupported, displayName() + " cannot be written");
    }
    /// Consecutive pieces of a file being written; an error stops the write.
    using ByteSink = std::function<Status(std::span<const std::byte>)>;
    /// Serialise a trial in pieces, so a long trial is never held twice in memory. The default
    /// hands write()'s whole output over at once; C3D streams its frames in blocks of a few MB.
    virtual Status writeTo(const Trial& trial, const ByteSink& sink, const WriteOptions& options) const
    {
        std::vector<std::byte> out;
        if (auto st = write(trial, out, options); !st)
            return st;
        return sink(out);
    }
};

class FormatRegistry
{
public:
    void add(std::unique_ptr<TrialFormat> format);
    const TrialFormat* find(const std::string& id) const;
    const std::vector<std::unique_ptr<TrialFormat>>& formats() const { return m_formats; }
    /// The best reader for this content: sniffing first, then the extension of `name`.
    const TrialFormat* detect(std::span<const std::byte> head, const std::string& name) const;
    /// The writer for a path's extension (".c3d" -> c3d, ".trc" -> trc, ".txt" -> mokka, ".csv" -> mokka).
    const TrialFormat* writerForPath(const std::string& path) const;

private:
    std::vector<std::unique_ptr<TrialFormat>> m_formats;
};

void registerBuiltinFormats(FormatRegistry& registry);
const FormatRegistry& builtinFormats();

/// Read a file: maps it into memory, detects the format, parses. Errors name the file.
Result<ReadOutcome> readTrialFile(const std::string& path, const ReadOptions& options = {});

/// Parse bytes already in memory with format detection (tests and fuzzers use this).
Result<ReadOutcome> readTrialBytes(
    std::span<const std::byte> bytes, const std::string& name, const ReadOptions& options = {});

/// Write a file in the given format (id; empty = from the extension), through a temporary file
/// in the target folder that is renamed over the target only when complete.
Status writeTrialFile(
    const Trial& trial, const std::string& path, const std::string& formatId = {}, const WriteOptions& options = {});

/// Atomic write of raw bytes (temp file + fsync + rename). Used by writeTrialFile.
///
/// The temporary file is `.NAME.trajfill-N.tmp` beside the target; it is removed on every error path
/// and, once installTempFileCleanupOnSignals() ran, on SIGINT, SIGTERM and SIGHUP. Before writing, stale
/// temporary files of this pattern in the target's folder (the user's own, regular, unchanged for over a
/// minute: left by a process that was killed) are removed.
///
/// A target that is a symlink, FIFO, device node or socket is refused (ErrorCode::Io, "... is a symbolic
/// link ...") unless `force`: then a symlink is followed and what it names is written, a FIFO or device is
/// written directly (not atomically, no temporary file). A regular file is always replaced atomically.
Status writeFileAtomic(const std::string& path, std::span<const std::byte> bytes, bool force = false);

/// The same, with the content produced in pieces: `produce` hands each piece to the sink it is
/// given. The target is replaced only when `produce` and every piece succeeded.
Status writeFileAtomic(
    const std::string& path, const std::function<Status(const TrialFormat::ByteSink&)>& produce, bool force = false);

/// The suffix pattern of writeFileAtomic's temporary files: ".NAME" + kTempFileMarker + "DIGITS.tmp".
inline constexpr const char* kTempFileMarker = ".trajfill-";

/// For programs (the CLI; the editor may too), never called by the library itself: installs handlers for
/// SIGINT, SIGTERM and SIGHUP (those whose action is still the default) that remove the temporary files
/// being written (removeTempFilesBeingWritten), then end the process with the signal's default action.
void installTempFileCleanupOnSignals();

/// Unlinks every temporary file writeFileAtomic is writing at this moment. Async-signal-safe (only
/// unlink(2) on paths registered beforehand), for a program's own signal handler.
void removeTempFilesBeingWritten() noexcept;

/// Removes the stale temporary files of writeFileAtomic in `dir` (see writeFileAtomic) older than
/// `minAgeSeconds`; returns how many were removed. writeFileAtomic calls it with 60 s.
std::size_t removeStaleTempFiles(const std::string& dir, int minAgeSeconds = 60);

} // namespace trajfill
