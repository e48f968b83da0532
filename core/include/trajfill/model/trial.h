// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/c3d_meta.h>
#include <trajfill/model/point_role.h>
#include <trajfill/model/trajectory.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace trajfill {

struct Marker
{
    std::string label;
    std::string description;
    Trajectory traj;
    PointRole role = PointRole::Marker; ///< set by the readers (assignPointRoles in trajfill/model/roles.h)
    DonorUse donorUse = DonorUse::ByRole; ///< the user's donor override; not saved in files
};

struct Event
{
    std::string label; ///< e.g. "Foot Strike"
    std::string context; ///< e.g. "Left"; may be empty
    std::string subject; ///< may be empty
    double time = 0.0; ///< seconds, as in the file (C3D EVENT:TIMES)
    std::string description;
};

/// Analog channels, decoded to physical values, kept for display and text export.
/// C3D writers use C3dMeta's raw bytes to write them back bit for bit.
struct AnalogData
{
    double rate = 0.0; ///< Hz; 0 when there is no analog data
    int samplesPerFrame = 0; ///< analog samples per point frame
    std::vector<std::string> labels;
    std::vector<std::string> units;
    std::vector<std::vector<float>> channels; ///< channels[c][sample]
    std::size_t channelCount() const { return labels.size(); }
};

/// Where a trial came from, for display (trajfill-cli info) and for choosing how to save.
struct SourceInfo
{
    std::string path;
    std::string format; ///< reader id: "c3d", "trc", "mokka", "nexus-csv", "csv"
    std::string detail; ///< e.g. "Intel float", "DEC int16 (scale 0.0744)"
};

/// The record of one fill applied to a trial: which marker, which frames, which method.
/// Written into C3D as parameter group TRAJFILL so a reopened file shows what was filled.
struct FillRecord
{
    std::string marker; ///< marker label
    FrameRange range; ///< 0-based frames filled
    std::string method; ///< method id, e.g. "lagrange5"
    std::map<std::string, std::string> params; ///< parameters as given
    std::string note; ///< e.g. "auto chose cubic-spline (0.41 mm)"
    /// The fill's estimated error (auto: mean and SD over its test gaps, mm); tests = 0 when unknown.
    double estimatedErrorMm = 0.0;
    double estimatedErrorSdMm = 0.0;
    int estimateTests = 0;

    /// A repair edit's record (method "edit-delete", "edit-swap", ... from trajfill/edit), not a fill:
    /// views that show filled samples skip it.
    bool isEdit() const { return method.rfind("edit-", 0) == 0; }
};

/// What a text reader read that the model has no field for, so that writing the trial back in the same format
/// keeps it (TRC: the header's keys and values, the PathFileType line, the Time column).
struct TextMeta
{
    std::string format; ///< the reader's id ("trc"); other formats' writers use only `times`
    std::vector<std::pair<std::string, std::string>> header; ///< header keys and values, in file order
    std::vector<std::string> pathFileType; ///< TRC: the PathFileType line's fields before the file name
    /// The Time column as read, one per frame; writers use it while it has one value per frame (edits that
    /// change the frames keep it in step or drop it), else times follow from the rate.
    std::vector<double> times;
};

/// A motion-capture trial: everything a reader found, in one value.
struct Trial
{
    double frameRate = 0.0; ///< point frames per second
    std::int64_t firstFrame = 1; ///< the file's own number of frame index 0 (C3D: 1-based)
    std::string units = "mm"; ///< point units
    std::vector<Marker> markers;
    std::vector<Event> events;
    AnalogData analog;
    std::vector<FillRecord> fills; ///< provenance of filled samples
    SourceInfo source;
    std::optional<C3dMeta> c3d; ///< C3D pass-through (parameters, header, raw analog); set by the C3D reader
    std::optional<TextMeta> text; ///< text-format pass-through; set by the TRC reader

    std::size_t frameCount() const { return markers.empty() ? m_frames : markers.front().traj.frameCount(); }
    /// For trials with no markers, the frame count still matters (analog-only C3D).
    void setFrameCountHint(std::size_t n) { m_frames = n; }

    /// Index of the marker with this label, or -1.
    int findMarker(const std::string& label) const;
    /// Index of the marker a user means by `name`: the exact label, or else the one label whose
    /// part after a Vicon subject prefix equals it ("LANK" finds "liu:LANK"); -1 if none or ambiguous.
    int findMarkerByName(const std::string& name) const;

    /// Frame index (0-based) to the file's numbering and back.
    std::int64_t toFileFrame(std::int64_t index) const { return index + firstFrame; }
    std::int64_t toIndex(std::int64_t fileFrame) const { return fileFrame - firstFrame; }
    double timeOf(std::int64_t index) const { return frameRate > 0 ? static_cast<double>(index) / frameRate : 0.0; }

private:
    std::size_t m_frames = 0;
};

} // namespace trajfill
