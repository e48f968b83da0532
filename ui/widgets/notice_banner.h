// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QFrame>

class QLabel;
class QPushButton;
class QToolButton;

namespace trajfill::ui {

/// A strip above the plots saying something the user must not miss about the open file (it
/// was truncated, repaired, or read with assumptions), with "Show details" and a close button.
class NoticeBanner : public QFrame
{
    Q_OBJECT
public:
    explicit NoticeBanner(QWidget* parent = nullptr);

    /// Show `text`; empty hides the banner.
    void showNotice(const QString& text);
    QString text() const;
    /// The open file's reader warnings: "walk.c3d was read with 2 warnings. The first: ...";
    /// none hides the banner.
    void showReaderWarnings(const QString& fileName, const QStringList& warnings);

signals:
    void detailsRequested();

private:
    QLabel* m_text = nullptr;
    QPushButton* m_details = nullptr;
    QToolButton* m_close = nullptr;
};

} // namespace trajfill::ui
