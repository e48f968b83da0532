// SPDX-License-Identifier: GPL-3.0-or-later
// The C3D format as a TrialFormat: sniffing, reading and writing live in c3d_reader.cpp / c3d_writer.cpp.
#include "io/c3d/c3d_internal.h"
#include "io/formats_private.h"

namespace trajfill {
namespace {

class C3dFormat final : public TrialFormat
{
public:
    std::string id() const override { return "c3d"; }
    std::string displayName() const override { return "C3D"; }
    std::vector<std::string> extensions() const override { return { "c3d" }; }
    bool canWrite() const override { return true; }
    int sniff(std::span<const std::byte> head) const override { return io::c3d::sniffC3d(head); }
    Result<ReadOutcome> read(
        std::span<const std::byte> bytes, const std::string& name, const ReadOptions& options) const override
    {
        return io::c3d::readC3d(bytes, name, options);
    }
    Status write(const Trial& trial, std::vector<std::byte>& out, const WriteOptions& options) const override
    {
        return io::c3d::writeC3d(trial, out, options);
    }
    Status writeTo(const Trial& trial, const ByteSink& sink, const WriteOptions& options) const override
    {
        return io::c3d::writeC3d(trial, sink, options);
    }
};

} // namespace

std::unique_ptr<TrialFormat> makeC3dFormat()
{
    return std::make_unique<C3dFormat>();
}

} // namespace trajfill
