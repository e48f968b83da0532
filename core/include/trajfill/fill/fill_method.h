// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/frame_range.h>
#include <trajfill/model/patch.h>
#include <trajfill/model/trial.h>
#include <trajfill/util/result.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace trajfill {

/// A method parameter described as data, so the editor builds its form and the CLI parses
/// `--param key=value` from the same description.
struct ParamSpec
{
    enum class Kind { Int, Double, Bool, Choice, Marker, MarkerList };
    std::string key; ///< stable, e.g. "degree"
    std::string label; ///< for the form, e.g. "Degree"
    Kind kind = Kind::Double;
    std::string defaultValue; ///< as text ("5", "0.5", "true", "auto", "")
    double min = 0.0; ///< Int/Double only
    double max = 0.0;
    std::vector<std::string> choices; ///< Choice only
    std::string help; ///< one sentence for a tooltip / --help
};

/// Parameter values as text, keyed by ParamSpec::key. Missing keys take the default.
class ParamValues
{
public:
    ParamValues() = default;
    ParamValues(std::map<std::string, std::string> v)
        : m_values(std::move(v))
    {
    }

    void set(const std::string& key, std::string value) { m_values[key] = std::move(value); }
    bool has(const std::string& key) const { return m_values.count(key) != 0; }
    std::string text(const std::string& key, const std::string& fallback = {}) const;
    double number(const std::string& key, double fallback) const;
    std::int64_t integer(const std::string& key, std::int64_t fallback) const;
    bool flag(const std::string& key, bool fallback) const;
    /// Comma-separated list ("LASI,RASI"); empty if absent.
    std::vector<std::string> list(const std::string& key) const;
    const std::map<std::string, std::string>& all() const { return m_values; }

private:
    std::map<std::string, std::string> m_values;
};

/// What to fill: one gap of one marker of a trial.
struct FillRequest
{
    const Trial* trial = nullptr;
    std::size_t marker = 0;
    FrameRange gap; ///< missing frames to fill
    ParamValues params;
};

/// A fill's error as measured on test gaps (auto): mean and spread over the test gaps of each
/// test gap's mean 3D error, in mm.
struct FillEstimate
{
    /// Where one test gap was punched: a marker (the gap's own, or a neighbour's for a
    /// cross-marker test) over frames of the trial.
    struct TestGap
    {
        std::size_t marker = 0;
        FrameRange frames;
    };
    double meanMm = 0.0;
    double sdMm = 0.0;
    int tests = 0;
    std::vector<TestGap> testGaps; ///< the test gaps measured: the same marker's by frame, then neighbours'
};

/// A successful fill: the patch to apply plus what a user should see about it.
struct FillOutcome
{
    TrajectoryPatch patch; ///< covers exactly FillRequest::gap, all samples valid
    std::vector<std::int64_t> contextFrames; ///< frames of the target the method used (for plot marks)
    std::vector<std::size_t> donors; ///< donor markers used, if any
    std::string note; ///< e.g. "donor LFHD", "auto: cubic-spline, 0.41 mm"
    std::string chosenMethod; ///< for auto: the method that won; else the method's id
    std::optional<FillEstimate> estimate; ///< auto: the error measured on its test gaps
};

/// The requirements a method states up front (the editor uses them to mark context frames).
struct FillRequirements
{
    int framesBefore = 1; ///< valid frames needed before the gap
    int framesAfter = 1; ///< valid frames needed after the gap
    int donorsNeeded = 0; ///< donor markers needed (0 = single-marker method)
};

class FillMethod
{
public:
    virtual ~FillMethod() = default;
    virtual std::string id() const = 0; ///< stable: "linear", "lagrange5", "cubic-spline"...
    virtual std::string displayName() const = 0; ///< "Lagrange, degree 5"
    virtual std::string description() const = 0; ///< one or two sentences, incl. node rule
    virtual std::vector<ParamSpec> parameters() const { return {}; }
    virtual FillRequirements requirements(const ParamValues& params, std::int64_t gapLength) const = 0;
    /// Fill one gap. Never touches samples outside the gap; deterministic; a refusal names
    /// its reason in words a user understands.
    virtual Result<FillOutcome> fill(const FillRequest& request) const = 0;
};

/// Explicit registry of fill methods (no static self-registration).
class FillRegistry
{
public:
    void add(std::unique_ptr<FillMethod> method);
    const FillMethod* find(const std::string& id) const;
    const std::vector<std::unique_ptr<FillMethod>>& methods() const { return m_methods; }
    std::vector<std::string> ids() const;

private:
    std::vector<std::unique_ptr<FillMethod>> m_methods;
};

/// Check one parameter value against the method's ParamSpecs, as the CLI's --param and the
/// editor's method form both need: the key is one of the method's; Int and Double values are
/// numbers as ParamValues reads them (C-locale text, whatever the process locale), finite, from
/// min to max, Int ones whole; Bool values are true/false, 1/0, yes/no or on/off; Choice values
/// are among the choices. Marker-valued parameters need a trial: validateMarkerParams.
/// Fails with InvalidArgument and a message for the user ("parameter degree must be an integer
/// from 1 to 9", "method linear has no parameter 'x' (it takes none)").
Status validateParam(const FillMethod& method, const std::string& key, const std::string& value);

/// validateParam for every value, in key order; the first problem fails.
Status validateParams(const FillMethod& method, const ParamValues& values);

/// Marker and MarkerList values name markers of the trial (Trial::findMarker; "auto" and empty
/// mean automatic). Fails with InvalidArgument: "parameter donors: no marker named 'X'".
Status validateMarkerParams(const FillMethod& method, const ParamValues& values, const Trial& trial);

/// Register every built-in method into the registry.
void registerBuiltinFillMethods(FillRegistry& registry);

/// The process-wide registry with all built-in methods (created on first use).
const FillRegistry& builtinFillMethods();

} // namespace trajfill
