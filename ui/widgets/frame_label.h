// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QLabel>

namespace trajfill::ui {

class Document;

/// The status bar's "frame 825 | 5.156 s" under the mouse, in the file's numbering; empty when
/// the mouse is off the trial, and cleared when the trial or its properties change.
class FrameLabel : public QLabel
{
    Q_OBJECT
public:
    explicit FrameLabel(Document* document, QWidget* parent = nullptr);

    /// Show frame `index` (0-based) of the document's trial; out of range clears.
    void showFrame(qint64 index);

private:
    Document* m_document;
};

} // namespace trajfill::ui
