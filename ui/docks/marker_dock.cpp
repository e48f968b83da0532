// SPDX-License-Identifier: GPL-3.0-or-later
#include "docks/marker_dock.h"

#include "docks/list_table.h"
#include "document.h"
#include "models/marker_list_model.h"

#include <QAction>
#include <QActionGroup>
#include <QCheckBox>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLineEdit>
#include <QMenu>
#include <QScrollBar>
#include <QSortFilterProxyModel>
#include <QTableView>
#include <QVBoxLayout>

#include <algorithm>

namespace trajfill::ui {

namespace {

/// The marker table's proxy: the label filter, and (unless shown) no never-seen point and no
/// model output (angles, forces ... stored as points), which have nothing to fill.
class MarkerFilterProxy : public QSortFilterProxyModel
{
public:
    using QSortFilterProxyModel::QSortFilterProxyModel;

    void setShowAll(bool all)
    {
        if (all == m_showAll)
            return;
        m_showAll = all;
        invalidateFilter();
    }

protected:
    bool filterAcceptsRow(int row, const QModelIndex& parent) const override
    {
        if (!m_showAll) {
            const auto* model = static_cast<const MarkerListModel*>(sourceModel());
            if (MarkerDock::hiddenByDefault(*model, row))
                return false;
        }
        return QSortFilterProxyModel::filterAcceptsRow(row, parent);
    }

private:
    bool m_showAll = false;
};

} // namespace

bool MarkerDock::hiddenByDefault(const MarkerListModel& model, int row)
{
    const GapSummary& s = model.summary(row);
    return model.role(row) == PointRole::ModelOutput || (s.frames > 0 && s.missing >= s.frames);
}

MarkerDock::MarkerDock(Document* document, MarkerListModel* model, QWidget* parent)
    : QDockWidget(tr("Markers"), parent)
    , m_document(document)
    , m_model(model)
    , m_proxy(new MarkerFilterProxy(this))
{
    setObjectName(QStringLiteral("markersDock"));
    m_proxy->setSourceModel(model);
    m_proxy->setSortRole(MarkerListModel::SortRole);
    m_proxy->setFilterKeyColumn(MarkerListModel::Label);
    m_proxy->setFilterCaseSensitivity(Qt::CaseInsensitive);

    auto* panel = new QWidget(this);
    auto* l = new QVBoxLayout(panel);
    l->setContentsMargins(4, 4, 4, 4);
    m_filter = new QLineEdit(panel);
    m_filter->setObjectName(QStringLiteral("markerFilter"));
    m_filter->setPlaceholderText(tr("Filter markers"));
    m_filter->setClearButtonEnabled(true);
    // Only a click enters the filter: it never takes the focus when the window opens or on Tab,
    // where it would swallow the editor's single-key shortcuts (N, P, Space, F, Z ...).
    m_filter->setFocusPolicy(Qt::ClickFocus);
    m_filter->installEventFilter(this);
    l->addWidget(m_filter);
    m_showAll = new QCheckBox(tr("Show model outputs, never-seen"), panel);
    m_showAll->setObjectName(QStringLiteral("showAllPoints"));
    m_showAll->setToolTip(tr("Points never measured in this trial and model outputs (angles, forces, "
                             "moments, powers) have nothing to fill; they are hidden unless this is on."));
    l->addWidget(m_showAll);
    m_view = makeListTable(panel, QStringLiteral("markerView"), m_proxy);
    m_view->setAlternatingRowColors(true);
    m_view->setContextMenuPolicy(Qt::CustomContextMenu);
    l->addWidget(m_view);
    setWidget(panel);

    connect(m_filter, &QLineEdit::textChanged, m_proxy,
        qOverload<const QString&>(&QSortFilterProxyModel::setFilterFixedString));
    connect(m_view->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
        [this] { emit currentMarkerChanged(currentMarker()); });
    connect(m_view, &QWidget::customContextMenuRequested, this, &MarkerDock::showContextMenu);
    connect(m_showAll, &QCheckBox::toggled, this, [this](bool all) {
        const int current = currentMarker();
        static_cast<MarkerFilterProxy*>(m_proxy)->setShowAll(all);
        if (current >= 0)
            selectMarker(current);
    });
}

bool MarkerDock::showsAllPoints() const
{
    return m_showAll->isChecked();
}

void MarkerDock::setShowAllPoints(bool all)
{
    m_showAll->setChecked(all);
}

int MarkerDock::currentMarker() const
{
    const QModelIndex pi = m_view->selectionModel()->currentIndex();
    return pi.isValid() ? m_proxy->mapToSource(pi).row() : -1;
}

void MarkerDock::selectMarker(int marker)
{
    if (marker < 0 || marker >= m_model->rowCount())
        return;
    if (!m_proxy->mapFromSource(m_model->index(marker, 0)).isValid())
        m_filter->clear();
    if (!m_proxy->mapFromSource(m_model->index(marker, 0)).isValid())
        m_showAll->setChecked(true); // a hidden point was asked for: show them
    const QModelIndex pi = m_proxy->mapFromSource(m_model->index(marker, 0));
    m_view->selectionModel()->setCurrentIndex(pi, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
    m_view->scrollTo(pi);
}

std::vector<std::size_t> MarkerDock::selectedMarkers() const
{
    std::vector<std::size_t> out;
    for (const QModelIndex& pi : m_view->selectionModel()->selectedRows())
        out.push_back(static_cast<std::size_t>(m_proxy->mapToSource(pi).row()));
    std::sort(out.begin(), out.end());
    return out;
}

int MarkerDock::contentWidth() const
{
    return tableContentWidth(m_view);
}

void MarkerDock::leaveFilter()
{
    if (m_filter->hasFocus())
        m_view->setFocus(Qt::OtherFocusReason);
}

bool MarkerDock::eventFilter(QObject* watched, QEvent* event)
{
    // Esc leaves the filter (its text stays), so the single-key shortcuts work again.
    if (watched == m_filter && event->type() == QEvent::KeyPress
        && static_cast<QKeyEvent*>(event)->key() == Qt::Key_Escape) {
        leaveFilter();
        return true;
    }
    return QDockWidget::eventFilter(watched, event);
}

void MarkerDock::showContextMenu(const QPoint& pos)
{
    // Use the clicked (or the selected) points as donors, never, or by their role
    // (Document::setDonorUse; the preview recomputes). Actions are named actionDonorAlways,
    // actionDonorNever and actionDonorByRole.
    const QModelIndex at = m_view->indexAt(pos);
    if (!at.isValid() || !m_document->hasTrial())
        return;
    std::vector<std::size_t> markers;
    if (m_view->selectionModel()->isRowSelected(at.row(), at.parent())) {
        for (const QModelIndex& pi : m_view->selectionModel()->selectedRows())
            markers.push_back(static_cast<std::size_t>(m_proxy->mapToSource(pi).row()));
    } else {
        markers.push_back(static_cast<std::size_t>(m_proxy->mapToSource(at).row()));
    }
    const Trial& t = m_document->trial();
    const DonorUse current = t.markers[markers.front()].donorUse;
    const bool same =
        std::all_of(markers.begin(), markers.end(), [&](std::size_t m) { return t.markers[m].donorUse == current; });
    QMenu menu(m_view);
    auto* group = new QActionGroup(&menu);
    Document* document = m_document;
    auto add = [&](const QString& text, const char* name, DonorUse use) {
        QAction* a = menu.addAction(text);
        a->setObjectName(QLatin1String(name));
        a->setCheckable(true);
        a->setChecked(same && use == current);
        group->addAction(a);
        connect(a, &QAction::triggered, document, [document, markers, use] {
            for (std::size_t m : markers)
                document->setDonorUse(m, use);
        });
    };
    add(tr("Use as donor"), "actionDonorAlways", DonorUse::Always);
    add(tr("Never use as donor"), "actionDonorNever", DonorUse::Never);
    add(tr("Donor by role"), "actionDonorByRole", DonorUse::ByRole);
    menu.exec(m_view->viewport()->mapToGlobal(pos));
}

} // namespace trajfill::ui
