// SPDX-License-Identifier: GPL-3.0-or-later
#include "compare/compare_view.h"

#include "compare/compare_model.h"
#include "document.h"
#include "fill/fill_controller.h"

#include <trajfill/eval/evaluation.h>
#include <trajfill/fill/fill_method.h>

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSortFilterProxyModel>
#include <QSpinBox>
#include <QTableView>
#include <QVBoxLayout>

namespace trajfill::ui {

namespace {

QColor methodColor(std::size_t i)
{
    // Distinct from the measured green and the preview red.
    static const QColor colors[] = { QColor(31, 119, 180), QColor(255, 127, 14), QColor(148, 103, 189),
                                     QColor(140, 86, 75),  QColor(227, 119, 194), QColor(23, 190, 207),
                                     QColor(188, 189, 34), QColor(127, 127, 127), QColor(0, 0, 0) };
    return colors[i % (sizeof(colors) / sizeof(colors[0]))];
}

} // namespace

CompareView::CompareView(Document* document, FillController* fill, QWidget* parent)
    : QWidget(parent)
    , m_document(document)
    , m_fill(fill)
    , m_model(new CompareModel(this))
    , m_table(new QTableView(this))
    , m_info(new QLabel(this))
    , m_count(new QSpinBox(this))
    , m_seed(new QSpinBox(this))
    , m_apply(new QPushButton(tr("Apply selected method"), this))
{
    auto* l = new QVBoxLayout(this);
    l->setContentsMargins(4, 4, 4, 4);
    auto* top = new QHBoxLayout;
    m_info->setWordWrap(true);
    top->addWidget(m_info, 1);
    top->addWidget(new QLabel(tr("Test gaps"), this));
    m_count->setRange(1, 500);
    m_count->setValue(20);
    top->addWidget(m_count);
    top->addWidget(new QLabel(tr("Seed"), this));
    m_seed->setRange(0, 1000000);
    m_seed->setValue(1);
    top->addWidget(m_seed);
    top->addWidget(m_apply);
    l->addLayout(top);
    m_table->setModel(m_model);
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->setSelectionMode(QAbstractItemView::SingleSelection);
    m_table->verticalHeader()->hide();
    m_table->horizontalHeader()->setStretchLastSection(true);
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    l->addWidget(m_table);
    connect(m_apply, &QPushButton::clicked, this, [this] {
        const int r = selectedRow();
        if (r >= 0 && m_model->row(r).fills)
            emit applyRequested(m_model->row(r).id);
    });
    connect(m_table, &QTableView::doubleClicked, this, [this](const QModelIndex& i) {
        if (i.isValid() && m_model->row(i.row()).fills)
            emit applyRequested(m_model->row(i.row()).id);
    });
    connect(m_count, &QSpinBox::valueChanged, this, &CompareView::refresh);
    connect(m_seed, &QSpinBox::valueChanged, this, &CompareView::refresh);
    connect(document, &Document::trajectoryChanged, this, [this](int marker, qint64, qint64) {
        if (marker == m_marker)
            refresh();
    });
    connect(document, &Document::markersReset, this, [this] {
        m_marker = -1;
        refresh();
    });
    refresh();
}

void CompareView::setActive(bool active)
{
    m_active = active;
    refresh();
}

void CompareView::setGap(int marker, FrameRange gap)
{
    if (marker == m_marker && gap == m_gap)
        return;
    m_marker = marker;
    m_gap = gap;
    refresh();
}

void CompareView::setTestGapCount(int n)
{
    m_count->setValue(n);
}

void CompareView::setSeed(int seed)
{
    m_seed->setValue(seed);
}

int CompareView::selectedRow() const
{
    const QModelIndex i = m_table->selectionModel()->currentIndex();
    return i.isValid() ? i.row() : -1;
}

void CompareView::refresh()
{
    std::vector<CompareModel::Row> rows;
    m_overlays.clear();
    const Trial& t = m_document->trial();
    const bool ok = m_active && m_document->hasTrial() && m_marker >= 0
        && static_cast<std::size_t>(m_marker) < t.markers.size() && !m_gap.empty();
    bool stillMissing = false;
    if (ok)
        for (std::int64_t f = m_gap.begin; f < m_gap.end && !stillMissing; ++f)
            stillMissing = !t.markers[static_cast<std::size_t>(m_marker)].traj.isValid(f);
    if (!ok || !stillMissing) {
        m_info->setText(m_active ? tr("Select an open gap to compare the fill methods on it.") : QString());
        m_model->setRows({});
        m_apply->setEnabled(false);
        emit overlaysChanged();
        return;
    }
    const auto marker = static_cast<std::size_t>(m_marker);
    const auto& methods = builtinFillMethods().methods();
    EvalConfig cfg;
    cfg.markers = { marker };
    cfg.gapLengths = { m_gap.size() };
    cfg.gapsPerLength = m_count->value();
    cfg.seed = static_cast<std::uint64_t>(m_seed->value());
    cfg.keepGapDetails = false;
    for (std::size_t i = 0; i < methods.size(); ++i) {
        const FillMethod& fm = *methods[i];
        CompareModel::Row row;
        row.id = QString::fromStdString(fm.id());
        row.name = QString::fromStdString(fm.displayName());
        row.color = methodColor(i);
        FillRequest req;
        req.trial = &t;
        req.marker = marker;
        req.gap = m_gap;
        Result<FillOutcome> r = fm.fill(req);
        if (r.ok()) {
            row.fills = true;
            TracePlotWidget::Overlay o;
            o.name = row.id; // short: the legend runs in one line under the plots
            o.color = row.color;
            o.range = r->patch.range;
            o.x = r->patch.x;
            o.y = r->patch.y;
            o.z = r->patch.z;
            m_overlays.push_back(std::move(o));
        } else {
            row.refusal = QString::fromStdString(r.error().message);
        }
        EvalMethod em;
        em.id = fm.id();
        cfg.methods.push_back(em);
        rows.push_back(std::move(row));
    }
    Result<EvalReport> report = evaluateFillMethods(t, cfg);
    QString info = tr("%1, %2 frames: fills of every method; errors from %3 test gaps of the same length (seed %4).")
                       .arg(QString::fromStdString(t.markers[marker].label))
                       .arg(m_gap.size())
                       .arg(cfg.gapsPerLength)
                       .arg(cfg.seed);
    if (report.ok()) {
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const EvalStats* s = report->find(marker, i, m_gap.size());
            if (!s || s->gaps == 0) {
                rows[i].evalNote = tr("no complete stretch long enough for test gaps");
                continue;
            }
            rows[i].evaluated = true;
            rows[i].meanMm = s->meanMm;
            rows[i].maxMm = s->maxMm;
            rows[i].edgeJumpMm = s->edgeJumpMm;
            rows[i].gaps = s->gaps;
            rows[i].failures = s->failures;
            if (s->failures > 0)
                rows[i].evalNote = tr("refused %1 of %2 test gaps").arg(s->failures).arg(s->gaps);
        }
        if (!report->warnings.empty())
            info += QLatin1Char(' ') + QString::fromStdString(report->warnings.front());
    } else {
        info += QLatin1Char(' ') + tr("Evaluation failed: %1").arg(QString::fromStdString(report.error().message));
    }
    m_info->setText(info);
    m_model->setRows(std::move(rows));
    m_table->resizeColumnsToContents();
    const int best = m_model->bestRow();
    if (best >= 0)
        m_table->selectionModel()->setCurrentIndex(m_model->index(best, 0), QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
    m_apply->setEnabled(m_model->rowCount() > 0);
    emit overlaysChanged();
}

} // namespace trajfill::ui
