// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/frame_range.h>
#include <trajfill/model/patch.h>
#include <trajfill/model/trial.h>
#include <trajfill/model/trial_properties.h>

#include <QObject>
#include <QString>

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

class QUndoStack;

namespace trajfill::ui {

/// The one open trial, its undo history and its transient per-gap notes (refusals).
/// All edits go through swapPatch(), called by undo commands only.
class Document : public QObject
{
    Q_OBJECT
public:
    explicit Document(QObject* parent = nullptr);
    ~Document() override;

    bool hasTrial() const { return m_hasTrial; }
    const Trial& trial() const { return *m_trial; }
    /// The trial as it is now, for a worker thread. Edits made while a snapshot is held go to
    /// a copy (copy on write), so the snapshot never changes under the worker.
    std::shared_ptr<const Trial> snapshot() const { return m_trial; }
    /// Replace the trial (after a load): clears the history and the notes, emits markersReset().
    void setTrial(Trial trial, const QString& path);
    void close();

    QString path() const { return m_path; }
    void setPath(const QString& path);
    QString displayName() const;

    QUndoStack* undoStack() const { return m_undoStack; }
    bool isModified() const;
    void markSaved();

    /// Exchange the patch with the trial (apply / undo). Emits trajectoryChanged.
    void swapPatch(TrajectoryPatch& patch);
    /// Every marker frame range an edit has touched since the trial was set (applied or undone):
    /// the crash-recovery journal saves the samples of these ranges as they are now.
    const std::vector<std::pair<std::size_t, FrameRange>>& touchedRanges() const { return m_touched; }

    /// Why a fill of this gap was refused (empty when none was).
    QString refusal(std::size_t marker, FrameRange range) const;
    void setRefusal(std::size_t marker, FrameRange range, const QString& reason);
    /// Forget every refusal note (the batch fill that made them was undone).
    void clearRefusals();

    /// Exchange the whole trial with `other` (a structural edit: rename, delete a marker, crop;
    /// TrialEditCommand does it, so it is an undo step; calling it twice restores the trial).
    /// The undo history stays; emits markersReset().
    void swapTrial(Trial& other);

    /// Set the trial's frame rate, units and first frame (TrialPropertiesCommand does it, so
    /// it is an undo step). Emits propertiesChanged().
    void setProperties(const TrialProperties& properties);

    /// The fill record covering this frame range of the marker, or nullptr.
    const FillRecord* fillRecordFor(std::size_t marker, FrameRange range) const;

    /// The user's donor override of one point (Marker::donorUse). A setting of this session,
    /// like the refusal notes: it changes no sample and is not saved in files, so it is not an
    /// undo step and does not mark the document modified. Emits donorUseChanged() (the fill
    /// preview recomputes) when the value changes. A worker's snapshot is not changed.
    void setDonorUse(std::size_t marker, DonorUse use);

signals:
    void trajectoryChanged(int marker, qint64 begin, qint64 end);
    /// The markers changed as a whole: a trial was set or closed (trialOpened() came first), or a
    /// structural edit (swapTrial) renamed, removed or cropped them.
    void markersReset();
    /// Another trial (or none) was set: what belonged to the file before (its reader warnings) goes.
    void trialOpened();
    void donorUseChanged(int marker);
    void notesChanged();
    /// The frame rate, units or first frame changed: times, frame numbers and ms change.
    void propertiesChanged();
    void modifiedChanged(bool modified);
    void pathChanged(const QString& path);

private:
    std::shared_ptr<Trial> m_trial = std::make_shared<Trial>();
    bool m_hasTrial = false;
    QString m_path;
    QUndoStack* m_undoStack = nullptr;
    std::map<std::pair<std::size_t, std::pair<std::int64_t, std::int64_t>>, QString> m_refusals;
    std::vector<std::pair<std::size_t, FrameRange>> m_touched;
};

} // namespace trajfill::ui
