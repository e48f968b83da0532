// SPDX-License-Identifier: GPL-3.0-or-later
#include "sample_paths.h"

#include <system_error>

#ifndef TRAJFILL_SAMPLES_DIR
#define TRAJFILL_SAMPLES_DIR ""
#endif

namespace trajfill::cli {

namespace fs = std::filesystem;

fs::path executableDir()
{
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec || exe.empty())
        return {};
    return exe.parent_path();
}

std::string findSampleFileIn(const fs::path& exeDir, const std::string& compiledIn, const std::string& name)
{
    std::error_code ec;
    if (!exeDir.empty()) {
        const fs::path installed = (exeDir / ".." / "share" / "trajfill" / "samples" / name).lexically_normal();
        if (fs::is_regular_file(installed, ec))
            return installed.string();
    }
    return (fs::path(compiledIn) / name).string();
}

std::string findSampleFile(const std::string& name)
{
    return findSampleFileIn(executableDir(), TRAJFILL_SAMPLES_DIR, name);
}

} // namespace trajfill::cli
