// SPDX-License-Identifier: GPL-3.0-or-later
#include "welcome_page.h"

#include <QDir>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

namespace trajfill::ui {

WelcomePage::WelcomePage(const QString& samplePath, QWidget* parent)
    : QWidget(parent)
{
    setObjectName(QStringLiteral("welcomePage"));
    auto* l = new QVBoxLayout(this);
    l->addStretch();
    auto* title = new QLabel(tr("<h2>TrajFill</h2><p>Open a C3D, TRC, Mokka text, CSV, Qualisys TSV or OptiTrack "
                                "Motive CSV trial to find and fill "
                                "the gaps in its marker trajectories.</p>"),
        this);
    title->setAlignment(Qt::AlignCenter);
    title->setWordWrap(true); // the page never sets the window's minimum width
    l->addWidget(title);
    auto* row = new QHBoxLayout;
    row->addStretch();
    auto* openButton = new QPushButton(tr("Open a file..."), this);
    auto* sampleButton = new QPushButton(tr("Open the sample trial"), this);
    sampleButton->setObjectName(QStringLiteral("openSample"));
    row->addWidget(openButton);
    row->addWidget(sampleButton);
    row->addStretch();
    l->addLayout(row);
    auto* sampleLabel = new QLabel(this);
    sampleLabel->setAlignment(Qt::AlignCenter);
    l->addWidget(sampleLabel);
    l->addStretch();
    sampleButton->setEnabled(!samplePath.isEmpty());
    // The file name only: a long install path would widen the window's minimum.
    sampleLabel->setWordWrap(true);
    sampleLabel->setText(samplePath.isEmpty() ? tr("(no sample trial found next to the program)")
                                              : tr("Sample: %1").arg(QFileInfo(samplePath).fileName()));
    sampleLabel->setToolTip(QDir::toNativeSeparators(samplePath));
    connect(openButton, &QPushButton::clicked, this, &WelcomePage::openRequested);
    connect(sampleButton, &QPushButton::clicked, this, &WelcomePage::openSampleRequested);
}

} // namespace trajfill::ui
