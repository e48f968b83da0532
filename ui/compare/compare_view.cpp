// SPDX-License-Identifier: GPL-3.0-or-later
#include "compare/compare_view.h"

#include "compare/compare_model.h"
#include "document.h"
#include "fill/fill_controller.h"
#include "style/method_palette.h"

#include <trajfill/eval/evaluation.h>
#include <trajfill/fill/fill_method.h>

#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSortFilterProxyModel>
#include <QSpinBox>
#include <QTableView>
#include <QVBoxLayout>

#include <algorithm>
#include <memory>

namespace trajfill::ui {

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
    // The table left, what it shows and its settings in a narrow column right: the panel stays
    // short, so the trace plots above it keep their height (a small window scrolls the table).
    auto* l = new QHBoxLayout(this);
    l->setContentsMargins(4, 4, 4, 4);
    auto* side = new QVBoxLayout;
    m_info->setWordWrap(true);
    m_info->setObjectName(QStringLiteral("compareInfo"));
    m_info->setAlignment(Qt::AlignLeft | Qt::AlignTop);
    m_info->setMinimumWidth(220);
    m_info->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::MinimumExpanding);
    auto* settings = new QFormLayout;
    m_count->setRange(1, 500);
    m_count->setValue(20);
    settings->addRow(tr("Test gaps"), m_count);
    m_seed->setRange(0, 1000000);
    m_seed->setValue(1);
    settings->addRow(tr("Seed"), m_seed);
    side->addWidget(m_info, 1);
    side->addLayout(settings);
    side->addWidget(m_apply);
    auto* sideWidget = new QWidget(this);
    sideWidget->setLayout(side);
    side->setContentsMargins(0, 0, 0, 0);
    sideWidget->setFixedWidth(std::max(260, m_apply->sizeHint().width() + 20));
    m_table->setModel(m_model);
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->setSelectionMode(QAbstractItemView::SingleSelection);
    m_table->verticalHeader()->hide();
    m_table->horizontalHeader()->setStretchLastSection(true);
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_table->setMinimumHeight(
        m_table->horizontalHeader()->sizeHint().height() + 3 * m_table->verticalHeader()->defaultSectionSize());
    l->addWidget(m_table, 1);
    l->addWidget(sideWidget);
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

CompareView::~CompareView() = default;

QSize CompareView::sizeHint() const
{
    // Header and about six rows: enough to see the best methods, short enough to leave the
    // trace plots readable at 1024 x 700; more rows scroll.
    const int rows =
        m_table->horizontalHeader()->sizeHint().height() + 6 * m_table->verticalHeader()->defaultSectionSize();
    return { 700, std::max(rows + 2 * m_table->frameWidth() + 8, 170) };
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

/// Every method's fill of a gap and its errors there: one comparison's result.
struct CompareComputed
{
    std::vector<CompareModel::Row> rows;
    std::vector<TracePlotWidget::Overlay> overlays;
    QString info;
};

namespace {

using Computed = CompareComputed;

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
        const MethodStyle style = MethodPalette::builtin().style(fm.id());
        row.color = style.color;
        row.dash = style.dash;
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
            o.dash = row.dash;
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
    m_job.abandon(); // a newer request makes a comparison under way stale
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
    if (t.frameCount() * t.markers.size() <= m_asyncThreshold) {
        showComparison(computeComparison(t, marker, gap, count, seed));
        return;
    }
    // Large trial: compute on a worker from a snapshot.
    m_info->setText(tr("Comparing every method on this gap..."));
    m_model->setRows({});
    m_apply->setEnabled(false);
    emit overlaysChanged();
    std::shared_ptr<const Trial> snap = m_document->snapshot();
    m_job.start(
        [snap, marker, gap, count, seed](
            JobControl&) { return std::make_shared<Computed>(computeComparison(*snap, marker, gap, count, seed)); },
        [this](std::shared_ptr<Computed> result) {
            if (result)
                showComparison(std::move(*result));
        });
}

void CompareView::showComparison(CompareComputed c)
{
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
}

} // namespace trajfill::ui
