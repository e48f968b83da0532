// SPDX-License-Identifier: GPL-3.0-or-later
// Placeholder: the C3D reader/writer lands here.
#include "io/formats_private.h"

namespace trajfill {
namespace {
class C3dFormat final : public TrialFormat
{
public:
    std::string id() const override { return "c3d"; }
    std::string displayName() const override { return "C3D"; }
    std::vector<std::string> extensions() const override { return { "c3d" }; }
    int sniff(std::span<const std::byte> head) const override
    {
        return head.size() >= 2 && static_cast<unsigned char>(head[1]) == 0x50 ? 90 : 0;
    }
    Result<ReadOutcome> read(std::span<const std::byte>, const std::string& name, const ReadOptions&) const override
    {
        return makeError(ErrorCode::Unsupported, name + ": C3D reading is not available yet");
    }
};
} // namespace

std::unique_ptr<TrialFormat> makeC3dFormat()
{
    return std::make_unique<C3dFormat>();
}
} // namespace trajfill
