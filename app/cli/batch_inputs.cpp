// SPDX-License-Identifier: GPL-3.0-or-later
#include "batch_inputs.h"

#include "cli_common.h"

#include <trajfill/io/formats.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fnmatch.h>
#include <fstream>
#include <set>
#include <span>
#include <system_error>

namespace fs = std::filesystem;

namespace trajfill::cli {

bool InputFilter::accepts(const std::string& name, const std::string& relativePath) const
{
    auto matches = [&](const std::string& glob) {
        return ::fnmatch(glob.c_str(), name.c_str(), 0) == 0 || ::fnmatch(glob.c_str(), relativePath.c_str(), 0) == 0;
    };
    if (!include.empty() && std::none_of(include.begin(), include.end(), matches))
        return false;
    return std::none_of(exclude.begin(), exclude.end(), matches);
}

bool looksLikeTrial(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return false;
    std::array<char, 4096> head {};
    in.read(head.data(), head.size());
    const auto n = static_cast<std::size_t>(in.gcount());
    if (n == 0)
        return false;
    // Cut at the last line end, as the registry does, so a text reader judges whole lines.
    std::size_t len = n;
    if (n == head.size()) {
        while (len > 0 && head[len - 1] != '\n')
            --len;
        if (len == 0)
            len = n;
    }
    const auto bytes = std::as_bytes(std::span(head.data(), len));
    for (const auto& f : builtinFormats().formats())
        if (f->canRead() && f->sniff(bytes) > 0)
            return true;
    return false;
}

namespace {

/// Extensions only trials have: such a file is an input even when its content is damaged (and then reported).
bool hasTrialExtension(const fs::path& p)
{
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext == ".c3d" || ext == ".trc";
}

bool hidden(const fs::path& p)
{
    const std::string n = p.filename().string();
    return !n.empty() && n[0] == '.';
}

struct Expander
{
    const InputFilter& filter;
    fs::path skip;
    std::set<std::string> seen;
    std::vector<BatchInput> out;

    bool isSkipped(const fs::path& p) const
    {
        std::error_code ec;
        return !skip.empty() && fs::equivalent(p, skip, ec);
    }

    void add(const std::string& path, const std::string& relativeDir)
    {
        std::error_code ec;
        const fs::path canon = fs::weakly_canonical(path, ec);
        if (!seen.insert(ec ? path : canon.string()).second)
            return;
        out.push_back({ path, relativeDir });
    }

    Status folder(const fs::path& root)
    {
        std::vector<std::pair<std::string, std::string>> found; // path, relative dir
        std::error_code ec;
        fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec), end;
        if (ec)
            return makeError(ErrorCode::Io, root.string() + ": the folder cannot be read (" + ec.message() + ")");
        for (; it != end; it.increment(ec)) {
            if (ec)
                return makeError(ErrorCode::Io, root.string() + ": the folder cannot be read (" + ec.message() + ")");
            const fs::path& p = it->path();
            if (hidden(p) || isSkipped(p)) {
                if (it->is_directory(ec))
                    it.disable_recursion_pending();
                continue;
            }
            if (!it->is_regular_file(ec))
                continue;
            const fs::path rel = p.lexically_relative(root);
            const std::string relDir = rel.parent_path().generic_string();
            if (!filter.accepts(p.filename().string(), rel.generic_string())
                || !(hasTrialExtension(p) || looksLikeTrial(p.string())))
                continue;
            found.emplace_back(p.string(), relDir);
        }
        std::sort(found.begin(), found.end());
        for (const auto& [p, rel] : found)
            add(p, rel);
        return Ok {};
    }

    Status list(const std::string& listPath, int depth)
    {
        if (depth > 8)
            return makeError(ErrorCode::InvalidArgument, listPath + ": lists name one another more than 8 deep");
        std::ifstream in(listPath);
        if (!in)
            return makeError(ErrorCode::InvalidArgument, listPath + ": the list file cannot be opened");
        const fs::path base = fs::path(listPath).parent_path();
        std::string line;
        while (std::getline(in, line)) {
            while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t'))
                line.pop_back();
            const auto start = line.find_first_not_of(" \t");
            if (start == std::string::npos || line[start] == '#')
                continue;
            fs::path p(line.substr(start));
            if (p.is_relative())
                p = base / p;
            if (auto st = one(p.string(), true, depth + 1); !st)
                return makeError(st.error().code, listPath + ": " + st.error().message);
        }
        return Ok {};
    }

    Status one(const std::string& input, bool fromList, int depth)
    {
        if (input.size() > 1 && input[0] == '@')
            return list(input.substr(1), depth);
        std::error_code ec;
        const auto st = fs::status(input, ec);
        if (ec || !fs::exists(st))
            return makeError(ErrorCode::InvalidArgument, input + ": no such file or folder");
        if (fs::is_directory(st))
            return folder(input);
        const fs::path p(input);
        if (fromList && !filter.accepts(p.filename().string(), p.generic_string()))
            return Ok {};
        add(input, {});
        return Ok {};
    }
};

} // namespace

Result<std::vector<BatchInput>> expandInputs(const std::vector<std::string>& inputs,
    const std::vector<std::string>& listFiles, const InputFilter& filter, const std::string& skipDir)
{
    Expander e { filter, skipDir.empty() ? fs::path() : fs::path(skipDir), {}, {} };
    for (const auto& in : inputs)
        if (auto st = e.one(in, false, 0); !st)
            return st.error();
    for (const auto& l : listFiles)
        if (auto st = e.list(l, 0); !st)
            return st.error();
    return std::move(e.out);
}

Result<std::pair<int, int>> parseShard(const std::string& text)
{
    const auto slash = text.find('/');
    int k = 0, n = 0;
    auto whole = [](std::string_view s, int& v) {
        const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        return ec == std::errc() && p == s.data() + s.size();
    };
    if (slash == std::string::npos || !whole(std::string_view(text).substr(0, slash), k)
        || !whole(std::string_view(text).substr(slash + 1), n) || n < 1 || k < 1 || k > n)
        return makeError(ErrorCode::InvalidArgument,
            "--shard '" + text
                + "': expected K/N with 1 <= K <= N (e.g. 3/8, or $SLURM_ARRAY_TASK_ID/"
                  "$SLURM_ARRAY_TASK_COUNT with --array=1-N)");
    return std::pair { k, n };
}

std::vector<BatchInput> selectShard(std::vector<BatchInput> inputs, int k, int n)
{
    std::sort(inputs.begin(), inputs.end(), [](const BatchInput& a, const BatchInput& b) { return a.path < b.path; });
    std::vector<BatchInput> out;
    for (std::size_t i = static_cast<std::size_t>(k - 1); i < inputs.size(); i += static_cast<std::size_t>(n))
        out.push_back(inputs[i]);
    return out;
}

} // namespace trajfill::cli
