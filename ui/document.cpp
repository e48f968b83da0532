// SPDX-License-Identifier: GPL-3.0-or-later
#include "document.h"

#include <QFileInfo>
#include <QUndoStack>

namespace trajfill::ui {

Document::Document(QObject* parent)
    : QObject(parent)
    , m_undoStack(new QUndoStack(this))
{
    connect(m_undoStack, &QUndoStack::cleanChanged, this, [this](bool clean) { emit modifiedChanged(!clean); });
}

Document::~Document()
{
    // Commands hold patches that refer to this document's trial; drop them first.
    m_undoStack->clear();
}

void Document::setTrial(Trial trial, const QString& path)
{
    m_undoStack->clear();
    m_trial = std::make_shared<Trial>(std::move(trial));
    m_hasTrial = true;
    m_touched.clear();
    m_refusals.clear();
    setPath(path);
    emit trialOpened();
    emit markersReset();
    emit modifiedChanged(false);
}

void Document::close()
{
    m_undoStack->clear();
    m_trial = std::make_shared<Trial>();
    m_hasTrial = false;
    m_touched.clear();
    m_refusals.clear();
    setPath({});
    emit trialOpened();
    emit markersReset();
    emit modifiedChanged(false);
}

void Document::setPath(const QString& path)
{
    if (m_path == path)
        return;
    m_path = path;
    emit pathChanged(path);
}

QString Document::displayName() const
{
    return m_path.isEmpty() ? tr("untitled") : QFileInfo(m_path).fileName();
}

bool Document::isModified() const
{
    return !m_undoStack->isClean();
}

void Document::markSaved()
{
    m_undoStack->setClean();
}

void Document::swapPatch(TrajectoryPatch& patch)
{
    if (m_trial.use_count() > 1)
        m_trial = std::make_shared<Trial>(*m_trial);
    patch.swapWith(*m_trial);
    m_touched.emplace_back(patch.marker, patch.range);
    emit trajectoryChanged(static_cast<int>(patch.marker), patch.range.begin, patch.range.end);
}

void Document::swapTrial(Trial& other)
{
    auto next = std::make_shared<Trial>(std::move(other));
    other = m_trial.use_count() > 1 ? Trial(*m_trial) : std::move(*m_trial);
    m_trial = std::move(next);
    // The refusal notes and the touched ranges name markers and frames of the old layout.
    m_refusals.clear();
    m_touched.clear();
    emit markersReset();
    emit notesChanged();
}

void Document::setProperties(const TrialProperties& properties)
{
    if (propertiesOf(*m_trial) == properties)
        return;
    if (m_trial.use_count() > 1)
        m_trial = std::make_shared<Trial>(*m_trial);
    applyProperties(*m_trial, properties);
    emit propertiesChanged();
}

QString Document::refusal(std::size_t marker, FrameRange range) const
{
    const auto it = m_refusals.find({ marker, { range.begin, range.end } });
    return it == m_refusals.end() ? QString() : it->second;
}

void Document::setRefusal(std::size_t marker, FrameRange range, const QString& reason)
{
    if (reason.isEmpty())
        m_refusals.erase({ marker, { range.begin, range.end } });
    else
        m_refusals[{ marker, { range.begin, range.end } }] = reason;
    emit notesChanged();
}

void Document::setDonorUse(std::size_t marker, DonorUse use)
{
    if (marker >= m_trial->markers.size() || m_trial->markers[marker].donorUse == use)
        return;
    if (m_trial.use_count() > 1)
        m_trial = std::make_shared<Trial>(*m_trial);
    m_trial->markers[marker].donorUse = use;
    emit donorUseChanged(static_cast<int>(marker));
}

const FillRecord* Document::fillRecordFor(std::size_t marker, FrameRange range) const
{
    if (marker >= m_trial->markers.size())
        return nullptr;
    const std::string& label = m_trial->markers[marker].label;
    for (auto it = m_trial->fills.rbegin(); it != m_trial->fills.rend(); ++it) {
        if (it->marker == label && !it->isEdit() && it->range.overlaps(range))
            return &*it;
    }
    return nullptr;
}

void Document::clearRefusals()
{
    if (m_refusals.empty())
        return;
    m_refusals.clear();
    emit notesChanged();
}

} // namespace trajfill::ui
