// SPDX-License-Identifier: GPL-3.0-or-later
// Placeholder: the TRC, Mokka text, Nexus CSV and numeric CSV formats land here.
#include "io/formats_private.h"

namespace trajfill {
namespace {
class StubFormat final : public TrialFormat
{
public:
    StubFormat(std::string id, std::string name, std::vector<std::string> ext)
        : m_id(std::move(id)), m_name(std::move(name)), m_ext(std::move(ext)) { }
    std::string id() const override { return m_id; }
    std::string displayName() const override { return m_name; }
    std::vector<std::string> extensions() const override { return m_ext; }
    int sniff(std::span<const std::byte>) const override { return 0; }
    Result<ReadOutcome> read(std::span<const std::byte>, const std::string& name, const ReadOptions&) const override
    {
        return makeError(ErrorCode::Unsupported, name + ": " + m_name + " reading is not available yet");
    }

private:
    std::string m_id, m_name;
    std::vector<std::string> m_ext;
};
} // namespace

std::unique_ptr<TrialFormat> makeTrcFormat() { return std::make_unique<StubFormat>("trc", "TRC", std::vector<std::string> { "trc" }); }
std::unique_ptr<TrialFormat> makeMokkaFormat() { return std::make_unique<StubFormat>("mokka", "Mokka text", std::vector<std::string> { "txt", "csv" }); }
std::unique_ptr<TrialFormat> makeNexusCsvFormat() { return std::make_unique<StubFormat>("nexus-csv", "Vicon Nexus CSV", std::vector<std::string> { "csv" }); }
std::unique_ptr<TrialFormat> makeCsvFormat() { return std::make_unique<StubFormat>("csv", "Numeric CSV", std::vector<std::string> { "csv", "txt" }); }
} // namespace trajfill
