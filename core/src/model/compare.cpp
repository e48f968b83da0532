// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/model/compare.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace trajfill {

namespace {

class Collector
{
public:
    Collector(CompareReport& report, std::size_t maxReported)
        : m_report(report)
        , m_max(maxReported)
    {
    }

    void add(const std::string& text)
    {
        ++m_report.total;
        if (m_report.differences.size() < m_max)
            m_report.differences.push_back(text);
    }

private:
    CompareReport& m_report;
    std::size_t m_max;
};

std::string num(double v)
{
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

bool close(double a, double b, const CompareOptions& o)
{
    if (a == b)
        return true;
    if (std::isnan(a) || std::isnan(b))
        return std::isnan(a) && std::isnan(b);
    return std::fabs(a - b) <= o.absTolerance + o.relTolerance * std::max(std::fabs(a), std::fabs(b));
}

bool ignored(const std::string& group, const std::string& name, const CompareOptions& o)
{
    for (const auto& rule : o.ignoredParameters) {
        if (rule == group + ":*" || rule == group + ":" + name)
            return true;
    }
    return false;
}

void compareMarkers(const Trial& e, const Trial& a, const CompareOptions& o, Collector& out, CompareReport& report)
{
    if (e.markers.size() != a.markers.size())
        out.add("marker count " + std::to_string(e.markers.size()) + " vs " + std::to_string(a.markers.size()));
    const std::size_t n = std::min(e.markers.size(), a.markers.size());
    for (std::size_t m = 0; m < n; ++m) {
        const Marker& me = e.markers[m];
        const Marker& ma = a.markers[m];
        const std::string who = "marker " + std::to_string(m + 1) + " (" + me.label + ")";
        if (me.label != ma.label)
            out.add(who + ": label \"" + me.label + "\" vs \"" + ma.label + "\"");
        if (me.description != ma.description)
            out.add(who + ": description \"" + me.description + "\" vs \"" + ma.description + "\"");
        const Trajectory& te = me.traj;
        const Trajectory& ta = ma.traj;
        if (te.frameCount() != ta.frameCount()) {
            out.add(who + ": " + std::to_string(te.frameCount()) + " frames vs " + std::to_string(ta.frameCount()));
            continue;
        }
        const bool residuals = o.compareResiduals && te.hasResidual() && ta.hasResidual();
        for (std::size_t f = 0; f < te.frameCount(); ++f) {
            const std::string at = who + " frame " + std::to_string(static_cast<std::int64_t>(f) + e.firstFrame);
            if ((te.valid[f] != 0) != (ta.valid[f] != 0)) {
                out.add(at + ": " + (te.valid[f] ? "valid" : "missing") + " vs " + (ta.valid[f] ? "valid" : "missing"));
                continue;
            }
            if (!te.valid[f])
                continue;
            ++report.samplesCompared;
            const double ce[3] = { te.x[f], te.y[f], te.z[f] };
            const double ca[3] = { ta.x[f], ta.y[f], ta.z[f] };
            static const char* axis[3] = { "x", "y", "z" };
            for (int c = 0; c < 3; ++c) {
                if (!close(ce[c], ca[c], o))
                    out.add(at + ": " + axis[c] + " " + num(ce[c]) + " vs " + num(ca[c]));
            }
            if (residuals && !close(te.residual[f], ta.residual[f], o))
                out.add(at + ": residual " + num(te.residual[f]) + " vs " + num(ta.residual[f]));
        }
    }
}

void compareAnalog(const Trial& e, const Trial& a, const CompareOptions& o, Collector& out)
{
    const AnalogData& ae = e.analog;
    const AnalogData& aa = a.analog;
    if (ae.rate != aa.rate)
        out.add("analog rate " + num(ae.rate) + " Hz vs " + num(aa.rate) + " Hz");
    if (ae.channelCount() != aa.channelCount()) {
        out.add(
            "analog channel count " + std::to_string(ae.channelCount()) + " vs " + std::to_string(aa.channelCount()));
        return;
    }
    for (std::size_t c = 0; c < ae.channelCount(); ++c) {
        const std::string who = "analog channel " + std::to_string(c + 1) + " (" + ae.labels[c] + ")";
        if (ae.labels[c] != aa.labels[c])
            out.add(who + ": label \"" + ae.labels[c] + "\" vs \"" + aa.labels[c] + "\"");
        const std::string ue = c < ae.units.size() ? ae.units[c] : std::string();
        const std::string ua = c < aa.units.size() ? aa.units[c] : std::string();
        if (ue != ua)
            out.add(who + ": unit \"" + ue + "\" vs \"" + ua + "\"");
        if (c >= ae.channels.size() || c >= aa.channels.size())
            continue;
        const auto& se = ae.channels[c];
        const auto& sa = aa.channels[c];
        if (se.size() != sa.size()) {
            out.add(who + ": " + std::to_string(se.size()) + " samples vs " + std::to_string(sa.size()));
            continue;
        }
        std::size_t bad = 0, first = 0;
        for (std::size_t i = 0; i < se.size(); ++i) {
            if (!close(se[i], sa[i], o)) {
                if (bad++ == 0)
                    first = i;
            }
        }
        if (bad)
            out.add(who + ": " + std::to_string(bad) + " samples differ, first at sample " + std::to_string(first)
                + " (" + num(se[first]) + " vs " + num(sa[first]) + ")");
    }
}

void compareEvents(const Trial& e, const Trial& a, Collector& out)
{
    if (e.events.size() != a.events.size()) {
        out.add("event count " + std::to_string(e.events.size()) + " vs " + std::to_string(a.events.size()));
        return;
    }
    for (std::size_t i = 0; i < e.events.size(); ++i) {
        const Event& ee = e.events[i];
        const Event& ea = a.events[i];
        const std::string who = "event " + std::to_string(i + 1) + " (" + ee.context + " " + ee.label + ")";
        if (ee.label != ea.label || ee.context != ea.context || ee.subject != ea.subject)
            out.add(
                who + ": named \"" + ea.context + " " + ea.label + "\" (subject \"" + ea.subject + "\") in the file");
        if (std::fabs(ee.time - ea.time) > 1e-6)
            out.add(who + ": time " + num(ee.time) + " s vs " + num(ea.time) + " s");
        if (ee.description != ea.description)
            out.add(who + ": description differs");
    }
}

struct ParamKey
{
    std::string group, name;
};

std::vector<std::pair<ParamKey, const C3dMeta::Item*>> namedParameters(const C3dMeta& meta, const CompareOptions& o)
{
    std::map<int, std::string> groups;
    for (const auto& it : meta.items)
        if (it.isGroup)
            groups[std::abs(static_cast<int>(it.groupId))] = it.name;
    std::vector<std::pair<ParamKey, const C3dMeta::Item*>> out;
    for (const auto& it : meta.items) {
        const int g = std::abs(static_cast<int>(it.groupId));
        const std::string group = it.isGroup ? it.name : (groups.count(g) ? groups[g] : "group " + std::to_string(g));
        const std::string name = it.isGroup ? std::string() : it.name;
        if (ignored(group, it.isGroup ? "*" : name, o) || ignored(group, name, o))
            continue;
        out.push_back({ { group, name }, &it });
    }
    return out;
}

void compareParameters(
    const C3dMeta& e, const C3dMeta& a, const CompareOptions& o, Collector& out, std::vector<std::string>& notes)
{
    const auto pe = namedParameters(e, o);
    const auto pa = namedParameters(a, o);
    std::map<std::string, std::size_t> indexA;
    for (std::size_t i = 0; i < pa.size(); ++i)
        indexA[pa[i].first.group + ":" + pa[i].first.name] = i;
    std::size_t lastPos = 0;
    bool orderReported = false;
    for (const auto& [key, item] : pe) {
        const std::string full = key.name.empty() ? "group " + key.group : "parameter " + key.group + ":" + key.name;
        const auto it = indexA.find(key.group + ":" + key.name);
        if (it == indexA.end()) {
            out.add(full + " is missing from the file");
            continue;
        }
        if (it->second < lastPos && !orderReported) {
            out.add(full + " is out of its original order");
            orderReported = true;
        }
        lastPos = it->second;
        const C3dMeta::Item& other = *pa[it->second].second;
        if (item->isGroup) {
            if (item->description != other.description)
                out.add(full + ": description differs");
            continue;
        }
        if (item->type != other.type)
            out.add(full + ": type " + std::to_string(item->type) + " vs " + std::to_string(other.type));
        else if (item->dims != other.dims)
            out.add(full + ": dimensions differ");
        else if (item->data != other.data)
            out.add(full + ": value differs");
        if (item->description != other.description)
            out.add(full + ": description differs");
        if (item->locked != other.locked)
            out.add(full + ": lock flag differs");
    }
    std::map<std::string, bool> inE;
    for (const auto& p : pe)
        inE[p.first.group + ":" + p.first.name] = true;
    for (const auto& [key, item] : pa) {
        const std::string full = key.group + ":" + key.name;
        if (inE.count(full))
            continue;
        if (std::find(o.addableParameters.begin(), o.addableParameters.end(), full) != o.addableParameters.end())
            notes.push_back("parameter " + full + " was added (the original lacked it)");
        else
            out.add((key.name.empty() ? "group " + key.group : "parameter " + key.group + ":" + key.name)
                + " was added to the file");
    }
}

void compareFills(const Trial& e, const Trial& a, Collector& out)
{
    if (e.fills.size() != a.fills.size()) {
        out.add("fill records " + std::to_string(e.fills.size()) + " vs " + std::to_string(a.fills.size()));
        return;
    }
    for (std::size_t i = 0; i < e.fills.size(); ++i) {
        const FillRecord& fe = e.fills[i];
        const FillRecord& fa = a.fills[i];
        if (fe.marker != fa.marker || fe.range != fa.range || fe.method != fa.method)
            out.add("fill record " + std::to_string(i + 1) + " (" + fe.marker + ", " + fe.method + ") differs");
    }
}

} // namespace

std::string CompareReport::summary() const
{
    if (same()) {
        std::string s = "identical (" + std::to_string(samplesCompared) + " samples compared)";
        for (const auto& n : notes)
            s += "; " + n;
        return s;
    }
    std::string s = std::to_string(total) + (total == 1 ? " difference" : " differences") + ":";
    for (const auto& d : differences)
        s += "\n- " + d;
    if (total > differences.size())
        s += "\n- ... and " + std::to_string(total - differences.size()) + " more";
    return s;
}

CompareReport compareTrials(const Trial& expected, const Trial& actual, const CompareOptions& options)
{
    CompareReport report;
    Collector out(report, options.maxReported);
    if (expected.frameCount() != actual.frameCount())
        out.add("frame count " + std::to_string(expected.frameCount()) + " vs " + std::to_string(actual.frameCount()));
    if (!close(expected.frameRate, actual.frameRate, options)
        && std::fabs(expected.frameRate - actual.frameRate) > 1e-6)
        out.add("frame rate " + num(expected.frameRate) + " Hz vs " + num(actual.frameRate) + " Hz");
    if (expected.firstFrame != actual.firstFrame)
        out.add("first frame " + std::to_string(expected.firstFrame) + " vs " + std::to_string(actual.firstFrame));
    if (expected.units != actual.units)
        out.add("units \"" + expected.units + "\" vs \"" + actual.units + "\"");
    compareMarkers(expected, actual, options, out, report);
    if (options.compareAnalog)
        compareAnalog(expected, actual, options, out);
    if (options.compareEvents)
        compareEvents(expected, actual, out);
    if (options.compareParameters && expected.c3d && actual.c3d)
        compareParameters(*expected.c3d, *actual.c3d, options, out, report.notes);
    else if (options.compareParameters && expected.c3d && !actual.c3d)
        out.add("the file read back carries no C3D parameters");
    if (options.compareFills)
        compareFills(expected, actual, out);
    return report;
}

} // namespace trajfill
