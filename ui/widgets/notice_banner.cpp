// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/notice_banner.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QStyle>
#include <QToolButton>

namespace trajfill::ui {

NoticeBanner::NoticeBanner(QWidget* parent)
    : QFrame(parent)
{
    setObjectName(QStringLiteral("noticeBanner"));
    setFrameShape(QFrame::StyledPanel);
    setAutoFillBackground(true);
    setStyleSheet(QStringLiteral("#noticeBanner { background: #fff4ce; border: 1px solid #d8b54a; }"));
    auto* l = new QHBoxLayout(this);
    l->setContentsMargins(8, 4, 4, 4);
    auto* icon = new QLabel(this);
    icon->setPixmap(style()->standardIcon(QStyle::SP_MessageBoxWarning).pixmap(18, 18));
    l->addWidget(icon);
    m_text = new QLabel(this);
    m_text->setObjectName(QStringLiteral("noticeText"));
    m_text->setWordWrap(true);
    m_text->setTextInteractionFlags(Qt::TextSelectableByMouse);
    l->addWidget(m_text, 1);
    m_details = new QPushButton(tr("Show details"), this);
    m_details->setObjectName(QStringLiteral("noticeDetails"));
    m_details->setAutoDefault(false);
    m_details->setFocusPolicy(Qt::TabFocus); // a click does not take the shortcuts' focus
    l->addWidget(m_details);
    m_close = new QToolButton(this);
    m_close->setObjectName(QStringLiteral("noticeClose"));
    m_close->setAutoRaise(true);
    m_close->setIcon(style()->standardIcon(QStyle::SP_TitleBarCloseButton));
    m_close->setToolTip(tr("Hide this notice (Reader Warnings in the Trial menu lists it again)"));
    m_close->setFocusPolicy(Qt::TabFocus);
    l->addWidget(m_close);
    connect(m_details, &QPushButton::clicked, this, &NoticeBanner::detailsRequested);
    connect(m_close, &QToolButton::clicked, this, &QWidget::hide);
    hide();
}

void NoticeBanner::showNotice(const QString& text)
{
    m_text->setText(text);
    setVisible(!text.isEmpty());
}

void NoticeBanner::showReaderWarnings(const QString& fileName, const QStringList& warnings)
{
    if (warnings.isEmpty()) {
        showNotice({});
        return;
    }
    // Truncated, repaired or read with assumptions: said where the user looks, not only in
    // the status bar.
    const QString first = warnings.front().simplified();
    showNotice(warnings.size() == 1
            ? tr("%1 was read with a warning: %2").arg(fileName, first)
            : tr("%1 was read with %2 warnings. The first: %3").arg(fileName).arg(warnings.size()).arg(first));
}

QString NoticeBanner::text() const
{
    return m_text->text();
}

} // namespace trajfill::ui
