// SPDX-License-Identifier: GPL-3.0-or-later
// Entry points of the C3D reader and writer (private to core).
#pragma once

#include <trajfill/io/formats.h>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace trajfill::io::c3d {

/// Confidence 0..100 that these first bytes are a C3D header.
int sniffC3d(std::span<const std::byte> head);
Result<ReadOutcome> readC3d(std::span<const std::byte> bytes, const std::string& name, const ReadOptions& options);
Status writeC3d(const Trial& trial, std::vector<std::byte>& out, const WriteOptions& options);
/// The same file handed to `sink` in pieces: header, parameters, then blocks of about 8 MB of frames.
Status writeC3d(const Trial& trial, const TrialFormat::ByteSink& sink, const WriteOptions& options);

/// Name of the TrajFill provenance group and the escape used in its CHAR values.
inline constexpr const char* kFillGroup = "TRAJFILL";

} // namespace trajfill::io::c3d
