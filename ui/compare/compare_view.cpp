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
#include <QtConcurrent/QtConcurrentRun>

#include <memory>

namespace trajfill::ui {

namespace {

QColor methodColor(std::size_t i)
{
    // Distinct from the measured green and the preview red.
    static const QColor colors[] = { QColor(31, 119, 180), QColor(255, 127, 14), QColor(148, 103, 189),
        QColor(140, 86, 75), QColor(227, 119, 194), QColor(23, 190, 207), QColor(188, 189, 34), QColor(127, 127, 127),
        QColor(0, 0, 0) };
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

namespace {

struct Computed
{
    std::vector<CompareModel::Row> rows;
    std::vector<TracePlotWidget::Overlay> overlays;
    QString info;
};

/// Every method's fill of the gap plus its punched-gap error on the same marker (pure: runs on a
/// worker for large trials).
Computed computeComparison(const Trial& t, std::size_t marker, FrameRange gap, int count, std::uint64_t seed)
{
    Computed out;
    const auto& methods = builtinFillMethods().methods();
    EvalConfig cfg;
    cfg.markers = { marker };
    cfg.gapLengths = { gap.size() };
    cfg.gapsPerLength = count;
    cfg.seed = seed;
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
        req.gap = gap;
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
            out.overlays.push_back(std::move(o));
        } else {
            row.refusal = QString::fromStdString(r.error().message);
        }
        EvalMethod em;
        em.id = fm.id();
        cfg.methods.push_back(em);
        out.rows.push_back(std::move(row));
    }
    Result<EvalReport> report = evaluateFillMethods(t, cfg);
    out.info =
        CompareView::tr("%1, %2 frames: fills of every method; errors from %3 test gaps of the same length (seed %4).")
            .arg(QString::fromStdString(t.markers[marker].label))
            .arg(gap.size())
            .arg(cfg.gapsPerLength)
            .arg(cfg.seed);
    if (report.ok()) {
        for (std::size_t i = 0; i < out.rows.size(); ++i) {
            const EvalStats* s = report->find(marker, i, gap.size());
            if (!s || s->gaps == 0) {
                out.rows[i].evalNote = CompareView::tr("no complete stretch long enough for test gaps");
                continue;
            }
            out.rows[i].evaluated = true;
            out.rows[i].meanMm = s->meanMm;
            out.rows[i].maxMm = s->maxMm;
            out.rows[i].edgeJumpMm = s->edgeJumpMm;
            out.rows[i].gaps = s->gaps;
            out.rows[i].failures = s->failures;
            if (s->failures > 0)
                out.rows[i].evalNote = CompareView::tr("refused %1 of %2 test gaps").arg(s->failures).arg(s->gaps);
        }
        if (!report->warnings.empty())
            out.info += QLatin1Char(' ') + QString::fromStdString(report->warnings.front());
    } else {
        out.info += QLatin1Char(' ')
            + CompareView::tr("Evaluation failed: %1").arg(QString::fromStdString(report.error().message));
    }
    return out;
}

} // namespace

void CompareView::refresh()
{
    ++m_generation;
    m_computing = false;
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
    const FrameRange gap = m_gap;
    const int count = m_count->value();
    const auto seed = static_cast<std::uint64_t>(m_seed->value());
    auto show = [this](Computed c) {
        m_computing = false;
        m_info->setText(c.info);
        m_overlays = std::move(c.overlays);
        m_model->setRows(std::move(c.rows));
        m_table->resizeColumnsToContents();
        const int best = m_model->bestRow();
        if (best >= 0)
            m_table->selectionModel()->setCurrentIndex(
                m_model->index(best, 0), QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
        m_apply->setEnabled(m_model->rowCount() > 0);
        emit overlaysChanged();
    };
    if (t.frameCount() * t.markers.size() <= m_asyncThreshold) {
        show(computeComparison(t, marker, gap, count, seed));
        return;
    }
    // Large trial: compute on a worker from a snapshot; a newer request makes this one stale.
    m_info->setText(tr("Comparing every method on this gap..."));
    m_model->setRows({});
    m_apply->setEnabled(false);
    emit overlaysChanged();
    m_computing = true;
    const quint64 generation = m_generation;
    std::shared_ptr<const Trial> snap = m_document->snapshot();
    auto* watcher = new QFutureWatcher<std::shared_ptr<Computed>>(this);
    connect(watcher, &QFutureWatcher<std::shared_ptr<Computed>>::finished, this, [this, watcher, generation, show] {
        auto result = watcher->result();
        watcher->deleteLater();
        if (generation == m_generation && result)
            show(std::move(*result));
    });
    watcher->setFuture(QtConcurrent::run([snap, marker, gap, count, seed] {
        return std::make_shared<Computed>(computeComparison(*snap, marker, gap, count, seed));
    }));
}

} // namespace trajfill::ui
