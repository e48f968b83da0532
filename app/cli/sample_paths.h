// SPDX-License-Identifier: GPL-3.0-or-later
// Where trajfill-cli finds the bundled sample trials: installed beside the program first
// (<exe dir>/../share/trajfill/samples, e.g. /usr/bin -> /usr/share/trajfill/samples), then the
// source tree's resources/samples compiled in (TRAJFILL_SAMPLES_DIR), for a program run from its build tree.
#pragma once

#include <filesystem>
#include <string>

namespace trajfill::cli {

/// The directory of the running executable (from /proc/self/exe); empty when it cannot be told.
std::filesystem::path executableDir();

/// `name` in the first of <exeDir>/../share/trajfill/samples and `compiledIn` that holds it as a regular
/// file; when neither does, the path in `compiledIn` (so an error names where it was expected).
std::string findSampleFileIn(
    const std::filesystem::path& exeDir, const std::string& compiledIn, const std::string& name);

/// findSampleFileIn(executableDir(), TRAJFILL_SAMPLES_DIR, name).
std::string findSampleFile(const std::string& name);

} // namespace trajfill::cli
