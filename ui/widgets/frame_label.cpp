// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/frame_label.h"

#include "document.h"

namespace trajfill::ui {

FrameLabel::FrameLabel(Document* document, QWidget* parent)
    : QLabel(parent)
    , m_document(document)
{
    setObjectName(QStringLiteral("cursorLabel"));
    setMinimumWidth(260);
    // No frame of the previous trial, no time at the old frame rate.
    connect(document, &Document::markersReset, this, &QLabel::clear);
    connect(document, &Document::propertiesChanged, this, &QLabel::clear);
}

void FrameLabel::showFrame(qint64 f)
{
    const Trial& t = m_document->trial();
    if (!m_document->hasTrial() || f < 0 || f >= static_cast<qint64>(t.frameCount())) {
        clear();
        return;
    }
    setText(tr("frame %1  |  %2 s").arg(t.toFileFrame(f)).arg(t.timeOf(f), 0, 'f', 3));
}

} // namespace trajfill::ui
