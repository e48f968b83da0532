// SPDX-License-Identifier: GPL-3.0-or-later
// The files a batch works on: expanded from files, folders (recursive, recognised by content) and list files,
// filtered by globs, and split into shards for job arrays.
#pragma once

#include <trajfill/util/result.h>

#include <string>
#include <vector>

namespace trajfill::cli {

struct BatchInput
{
    std::string path; ///< as the user named it, or the folder's path joined with the file's
    std::string relativeDir; ///< the file's folder under the folder it was found in ("" for a file named directly)
};

struct InputFilter
{
    std::vector<std::string> include; ///< globs (fnmatch); a file must match one, if any are given
    std::vector<std::string> exclude; ///< globs; a file matching one is left out
    /// Matched against the file's name and its path under the folder it was found in ("subject1/walk*.c3d").
    bool accepts(const std::string& name, const std::string& relativePath) const;
};

/// True when the first bytes of the file look like a trial to one of TrajFill's readers (content, not name).
bool looksLikeTrial(const std::string& path);

/// Expands inputs in order: a file is taken as it is (a file named directly is always tried, whatever its content,
/// so a bad one is reported), a folder is searched recursively for files that look like trials by content, or are named
/// .c3d or .trc (sorted by path; hidden files and folders and `skipDir` are left out), "@LIST" or a --list file names
/// one input per line (# starts a comment; relative paths are relative to the list's folder). The filter applies to
/// files found in folders and lists. A file reached twice is kept once. Errors: an input that does not exist, an
/// unreadable list.
Result<std::vector<BatchInput>> expandInputs(const std::vector<std::string>& inputs,
    const std::vector<std::string>& listFiles, const InputFilter& filter, const std::string& skipDir);

/// "K/N" with 1 <= K <= N.
Result<std::pair<int, int>> parseShard(const std::string& text);
/// The K-th of N shards: sorted by path, every N-th input starting at the K-th. The N shards of a list are
/// disjoint and together hold every input, whichever machine computes them.
std::vector<BatchInput> selectShard(std::vector<BatchInput> inputs, int k, int n);

} // namespace trajfill::cli
