// SPDX-License-Identifier: GPL-3.0-or-later
// Includes qcustomplot.h (slow to compile): keep plotting of the evaluation mode here only.
#include "eval/evaluation_window.h"

#include "document.h"
#include "eval/eval_table_model.h"

#include <trajfill/eval/evaluation_csv.h>
#include <trajfill/fill/donors.h>
#include <trajfill/fill/fill_method.h>
#include <trajfill/io/formats.h>

#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollBar>
#include <QSpinBox>
#include <QSplitter>
#include <QTableView>
#include <QTextStream>
#include <QTimer>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <cmath>
#include <limits>

namespace trajfill::ui {

namespace {

/// A small trial for telling methods apart: five markers on smooth, non-polynomial paths (enough
/// donors for every inter-marker method), one gap in the first.
Trial probeTrial()
{
    Trial t;
    t.frameRate = 100.0;
    for (int m = 0; m < 5; ++m) {
        Marker mk;
        mk.label = "probe" + std::to_string(m);
        mk.traj.resize(160);
        for (std::int64_t f = 0; f < 160; ++f) {
            const double s = static_cast<double>(f) * 0.05 + m;
            mk.traj.set(f, 100.0 * std::sin(s) + 7.0 * std::cos(3.1 * s), 40.0 * std::cos(1.7 * s) + m * 30.0,
                900.0 + 25.0 * std::sin(2.3 * s + 0.4));
        }
        t.markers.push_back(std::move(mk));
    }
    for (std::int64_t f = 70; f < 82; ++f)
        t.markers[0].traj.clear(f);
    return t;
}

QString safeName(QString s)
{
    for (QChar& c : s)
        if (!c.isLetterOrNumber() && c != QLatin1Char('-') && c != QLatin1Char('_'))
            c = QLatin1Char('_');
    return s;
}

} // namespace

EvaluationWindow::EvaluationWindow(Document* document, QWidget* parent)
    : QDialog(parent)
    , m_document(document)
    , m_model(new EvalTableModel(this))
    , m_markers(new QListWidget(this))
    , m_methods(new QListWidget(this))
    , m_lengths(new QLineEdit(QStringLiteral("5, 10, 20, 50"), this))
    , m_gaps(new QSpinBox(this))
    , m_seed(new QSpinBox(this))
    , m_simultaneous(new QSpinBox(this))
    , m_run(new QPushButton(tr("Run"), this))
    , m_cancel(new QPushButton(tr("Cancel"), this))
    , m_progress(new QProgressBar(this))
    , m_status(new QLabel(this))
    , m_length(new QComboBox(this))
    , m_statistic(new QComboBox(this))
    , m_table(new QTableView(this))
    , m_errorPlot(new QCustomPlot(this))
    , m_gapPlot(new QCustomPlot(this))
    , m_gapIndex(new QSpinBox(this))
    , m_gapLabel(new QLabel(this))
{
    setWindowTitle(tr("Evaluate fill methods - %1").arg(document->displayName()));
    setSizeGripEnabled(true);
    resize(1500, 950);

    const Trial& t = document->trial();
    QStringList wanted = { QStringLiteral("LBHD"), QStringLiteral("LWRA"), QStringLiteral("LANK") };
    bool anyWanted = false;
    m_markers->setSelectionMode(QAbstractItemView::MultiSelection);
    m_methods->setSelectionMode(QAbstractItemView::MultiSelection);
    for (std::size_t m : physicalMarkers(t)) {
        auto* item = new QListWidgetItem(QString::fromStdString(t.markers[m].label), m_markers);
        item->setData(Qt::UserRole, static_cast<qulonglong>(m));
        const bool pick = wanted.contains(item->text());
        item->setSelected(pick);
        anyWanted = anyWanted || pick;
    }
    if (!anyWanted)
        for (int i = 0; i < std::min(3, m_markers->count()); ++i)
            m_markers->item(i)->setSelected(true);
    const std::vector<std::string> defaults = defaultMethodIds();
    for (const auto& fm : builtinFillMethods().methods()) {
        auto* item = new QListWidgetItem(QString::fromStdString(fm->displayName()), m_methods);
        item->setData(Qt::UserRole, QString::fromStdString(fm->id()));
        item->setSelected(std::find(defaults.begin(), defaults.end(), fm->id()) != defaults.end());
    }
    m_gaps->setRange(1, 1000);
    m_gaps->setValue(20);
    m_seed->setRange(0, 1000000000);
    m_seed->setValue(1);
    m_simultaneous->setObjectName(QStringLiteral("simultaneousMarkers"));
    m_simultaneous->setRange(1, std::max(1, m_markers->count()));
    m_simultaneous->setValue(1);
    m_simultaneous->setToolTip(tr("Markers missing at once: each punched gap also blanks the N-1 physical markers "
                                  "nearest to the target over the same frames, so methods that use other markers "
                                  "are measured without them (Gloersen & Federolf 2016). 1 = only the target."));
    m_cancel->setEnabled(false);
    m_progress->setRange(0, 1000);
    m_progress->setValue(0);
    m_status->setWordWrap(true);

    auto* form = new QFormLayout;
    form->addRow(tr("Markers"), m_markers);
    form->addRow(tr("Gap lengths (frames)"), m_lengths);
    form->addRow(tr("Gaps per length"), m_gaps);
    form->addRow(tr("Seed"), m_seed);
    form->addRow(tr("Simultaneous markers"), m_simultaneous);
    form->addRow(tr("Methods"), m_methods);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(m_run);
    buttons->addWidget(m_cancel);
    auto* exportButton = new QPushButton(tr("Export table and figures..."), this);
    auto* left = new QVBoxLayout;
    left->addLayout(form);
    left->addLayout(buttons);
    left->addWidget(m_progress);
    left->addWidget(m_status);
    left->addWidget(exportButton);
    auto* leftWidget = new QWidget(this);
    leftWidget->setLayout(left);
    // The method names whole ("Woltring (quintic spline, GCVSPL)"), not clipped.
    for (QListWidget* list : { m_methods, m_markers })
        list->setMinimumWidth(
            list->sizeHintForColumn(0) + 2 * list->frameWidth() + list->verticalScrollBar()->sizeHint().width() + 4);
    leftWidget->setMaximumWidth(480);

    m_statistic->addItem(tr("mean mm"), static_cast<int>(EvalTableModel::Statistic::Mean));
    m_statistic->addItem(tr("RMSE mm"), static_cast<int>(EvalTableModel::Statistic::Rmse));
    m_statistic->addItem(tr("median mm"), static_cast<int>(EvalTableModel::Statistic::Median));
    m_statistic->addItem(tr("max mm"), static_cast<int>(EvalTableModel::Statistic::Max));
    m_length->setSizeAdjustPolicy(QComboBox::AdjustToContents);
    m_table->setModel(m_model);
    m_table->setSelectionMode(QAbstractItemView::SingleSelection);
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    auto* tableBar = new QHBoxLayout;
    tableBar->addWidget(new QLabel(tr("Gap length"), this));
    tableBar->addWidget(m_length);
    tableBar->addWidget(new QLabel(tr("Statistic"), this));
    tableBar->addWidget(m_statistic);
    tableBar->addStretch();
    auto* tableBox = new QWidget(this);
    auto* tl = new QVBoxLayout(tableBox);
    tl->setContentsMargins(0, 0, 0, 0);
    tl->addLayout(tableBar);
    tl->addWidget(m_table);
    // What bold and "*N" mean, in plain sight (not only in a tooltip).
    auto* tableLegend = new QLabel(EvalTableModel::legendText(), this);
    tableLegend->setObjectName(QStringLiteral("evalTableLegend"));
    tableLegend->setWordWrap(true);
    tl->addWidget(tableLegend);

    auto* gapBox = new QWidget(this);
    auto* gl = new QVBoxLayout(gapBox);
    gl->setContentsMargins(0, 0, 0, 0);
    auto* gapBar = new QHBoxLayout;
    gapBar->addWidget(new QLabel(tr("Punched gap"), this));
    m_gapIndex->setRange(1, 1);
    gapBar->addWidget(m_gapIndex);
    gapBar->addWidget(m_gapLabel, 1);
    gl->addLayout(gapBar);
    gl->addWidget(m_gapPlot, 1);
    m_gapPlot->setMinimumSize(400, 300);
    m_errorPlot->setMinimumSize(300, 300);

    // The table takes its natural height (header + rows); below it the error plot and the
    // punched-gap viewer share the rest side by side, the viewer wider.
    m_table->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    tableBox->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Maximum);
    auto* plots = new QSplitter(Qt::Horizontal, this);
    plots->setObjectName(QStringLiteral("evaluationPlots"));
    plots->setChildrenCollapsible(false);
    plots->addWidget(m_errorPlot);
    plots->addWidget(gapBox);
    plots->setStretchFactor(0, 2);
    plots->setStretchFactor(1, 3);
    plots->setSizes({ 400, 600 });
    auto* right = new QVBoxLayout;
    right->setContentsMargins(0, 0, 0, 0);
    right->addWidget(tableBox, 0);
    right->addWidget(plots, 1);
    auto* main = new QHBoxLayout(this);
    main->addWidget(leftWidget);
    main->addLayout(right, 1);
    fitTableHeight();
    connect(m_model, &QAbstractItemModel::modelReset, this, &EvaluationWindow::fitTableHeight);
    connect(m_model, &QAbstractItemModel::layoutChanged, this, &EvaluationWindow::fitTableHeight);
    connect(m_model, &QAbstractItemModel::rowsInserted, this, &EvaluationWindow::fitTableHeight);
    connect(m_model, &QAbstractItemModel::rowsRemoved, this, &EvaluationWindow::fitTableHeight);

    // Error plot: one graph per method, error against gap length.
    m_errorPlot->xAxis->setLabel(tr("gap length (frames)"));
    m_errorPlot->yAxis->setLabel(tr("mean error (mm)"));
    // The legend sits right of the axis rect, at the top, so it never covers a curve.
    QCPLegend* legend = m_errorPlot->legend;
    legend->setVisible(true);
    legend->setFont(QFont(font().family(), 8));
    legend->setBorderPen(Qt::NoPen);
    legend->setRowSpacing(0);
    m_errorPlot->axisRect()->insetLayout()->take(legend);
    auto* side = new QCPLayoutGrid;
    m_errorPlot->plotLayout()->addElement(0, 1, side);
    m_errorPlot->plotLayout()->setColumnStretchFactor(1, 0.001);
    side->setMargins(QMargins(0, 6, 6, 0));
    side->addElement(0, 0, legend);
    side->addElement(1, 0, new QCPLayoutElement(m_errorPlot));
    side->setRowStretchFactor(0, 0.001);
    legend->setLayer(QStringLiteral("legend"));
    // Gap plot: x, y, z stacked.
    m_gapPlot->plotLayout()->clear();
    for (int c = 0; c < 3; ++c) {
        auto* rect = new QCPAxisRect(m_gapPlot, true);
        m_gapPlot->plotLayout()->addElement(c, 0, rect);
        rect->axis(QCPAxis::atLeft)->setLabel(QStringLiteral("%1 (mm)").arg(QLatin1Char("xyz"[c])));
        rect->axis(QCPAxis::atBottom)->setTickLabels(c == 2);
        if (c == 2)
            rect->axis(QCPAxis::atBottom)->setLabel(tr("frame"));
    }

    // Fewer y ticks on short plots, so their labels never overlap (as in the trace plots).
    connect(m_gapPlot, &QCustomPlot::afterLayout, this, [this] {
        bool changed = false;
        for (int c = 0; c < m_gapPlot->axisRectCount(); ++c) {
            QCPAxisRect* rect = m_gapPlot->axisRect(c);
            const int count = std::clamp(rect->height() / 40, 2, 6);
            if (rect->axis(QCPAxis::atLeft)->ticker()->tickCount() != count) {
                rect->axis(QCPAxis::atLeft)->ticker()->setTickCount(count);
                changed = true;
            }
        }
        if (changed)
            m_gapPlot->replot(QCustomPlot::rpQueuedReplot);
    });

    connect(m_run, &QPushButton::clicked, this, &EvaluationWindow::run);
    connect(m_cancel, &QPushButton::clicked, this, &EvaluationWindow::cancel);
    connect(m_length, &QComboBox::currentIndexChanged, this, [this] {
        m_model->setGapLength(m_length->currentData().toLongLong());
        onCellChanged();
    });
    connect(m_statistic, &QComboBox::currentIndexChanged, this, [this] {
        m_model->setStatistic(static_cast<EvalTableModel::Statistic>(m_statistic->currentData().toInt()));
        refreshPlots();
    });
    connect(m_table->selectionModel(), &QItemSelectionModel::currentChanged, this, &EvaluationWindow::onCellChanged);
    connect(m_gapIndex, &QSpinBox::valueChanged, this, &EvaluationWindow::onCellChanged);
    connect(exportButton, &QPushButton::clicked, this, [this] {
        const QString dir =
            QFileDialog::getExistingDirectory(this, tr("Export into folder"), QFileInfo(m_document->path()).path());
        if (!dir.isEmpty())
            m_status->setText(tr("Wrote %1").arg(exportTo(dir).join(QStringLiteral(", "))));
    });
    m_job.setProgressHandler([this](int permille) { m_progress->setValue(permille); });
}

EvaluationWindow::~EvaluationWindow()
{
    cancel();
    m_job.waitForFinished();
}

void EvaluationWindow::configure(const std::vector<std::string>& markers, const std::vector<std::int64_t>& lengths,
    int gaps, int seed, const std::vector<std::string>& methods, int simultaneous)
{
    if (simultaneous > 0)
        m_simultaneous->setValue(simultaneous);
    if (!markers.empty())
        for (int i = 0; i < m_markers->count(); ++i)
            m_markers->item(i)->setSelected(
                std::find(markers.begin(), markers.end(), m_markers->item(i)->text().toStdString()) != markers.end());
    if (!lengths.empty()) {
        QStringList l;
        for (auto v : lengths)
            l << QString::number(v);
        m_lengths->setText(l.join(QStringLiteral(", ")));
    }
    if (gaps > 0)
        m_gaps->setValue(gaps);
    if (seed >= 0)
        m_seed->setValue(seed);
    if (!methods.empty())
        for (int i = 0; i < m_methods->count(); ++i)
            m_methods->item(i)->setSelected(std::find(methods.begin(), methods.end(),
                                                m_methods->item(i)->data(Qt::UserRole).toString().toStdString())
                != methods.end());
}

std::vector<std::string> EvaluationWindow::defaultMethodIds()
{
    // Fill one probe gap with every method; a method whose fill is bit-identical to one already
    // chosen adds only a duplicate column (and plot line), so it is left for the user to add.
    static const std::vector<std::string> ids = [] {
        const Trial probe = probeTrial();
        std::vector<std::string> out;
        std::vector<std::vector<double>> fills;
        for (const auto& fm : builtinFillMethods().methods()) {
            if (fm->id() == "auto") // re-runs every method per gap: opt in
                continue;
            FillRequest req;
            req.trial = &probe;
            req.marker = 0;
            req.gap = { 70, 82 };
            Result<FillOutcome> r = fm->fill(req);
            std::vector<double> v;
            if (r.ok()) {
                v = r->patch.x;
                v.insert(v.end(), r->patch.y.begin(), r->patch.y.end());
                v.insert(v.end(), r->patch.z.begin(), r->patch.z.end());
            }
            if (!v.empty() && std::find(fills.begin(), fills.end(), v) != fills.end())
                continue;
            if (!v.empty())
                fills.push_back(std::move(v));
            out.push_back(fm->id());
        }
        return out;
    }();
    return ids;
}

std::vector<std::string> EvaluationWindow::selectedMethodIds() const
{
    std::vector<std::string> out;
    for (int i = 0; i < m_methods->count(); ++i)
        if (m_methods->item(i)->isSelected())
            out.push_back(m_methods->item(i)->data(Qt::UserRole).toString().toStdString());
    return out;
}

EvalConfig EvaluationWindow::config() const
{
    EvalConfig cfg;
    for (int i = 0; i < m_markers->count(); ++i)
        if (m_markers->item(i)->isSelected())
            cfg.markers.push_back(static_cast<std::size_t>(m_markers->item(i)->data(Qt::UserRole).toULongLong()));
    for (const QString& part :
        m_lengths->text().split(QRegularExpression(QStringLiteral("[,; ]+")), Qt::SkipEmptyParts)) {
        bool ok = false;
        const long long v = part.toLongLong(&ok);
        if (ok && v > 0)
            cfg.gapLengths.push_back(v);
    }
    cfg.gapsPerLength = m_gaps->value();
    cfg.seed = static_cast<std::uint64_t>(m_seed->value());
    cfg.simultaneous = m_simultaneous->value();
    for (int i = 0; i < m_methods->count(); ++i)
        if (m_methods->item(i)->isSelected()) {
            EvalMethod em;
            em.id = m_methods->item(i)->data(Qt::UserRole).toString().toStdString();
            cfg.methods.push_back(em);
        }
    return cfg;
}

void EvaluationWindow::run()
{
    if (isRunning() || !m_document->hasTrial())
        return;
    EvalConfig cfg = config();
    if (cfg.markers.empty() || cfg.gapLengths.empty() || cfg.methods.empty()) {
        m_status->setText(tr("Choose at least one marker, one gap length and one method."));
        return;
    }
    m_status->setText(tr("Running..."));
    m_run->setEnabled(false);
    m_cancel->setEnabled(true);
    m_progress->setValue(0);
    // The worker reads a snapshot: the document may change (or close) meanwhile.
    std::shared_ptr<const Trial> trial = m_document->snapshot();
    m_job.start([trial, cfg](JobControl& control) { return evaluateFillMethods(*trial, cfg, control.callback()); },
        [this](Result<EvalReport> r) { onFinished(std::move(r)); });
}

void EvaluationWindow::cancel()
{
    m_job.cancel();
}

bool EvaluationWindow::isRunning() const
{
    return m_job.isRunning();
}

QString EvaluationWindow::status() const
{
    return m_status->text();
}

void EvaluationWindow::onFinished(Result<EvalReport> r)
{
    m_run->setEnabled(true);
    m_cancel->setEnabled(false);
    if (!r.ok()) {
        m_status->setText(r.error().code == ErrorCode::Cancelled
                ? tr("Cancelled.")
                : tr("Evaluation failed: %1").arg(QString::fromStdString(r.error().message)));
        emit finished(false);
        return;
    }
    m_progress->setValue(1000);
    m_report = std::make_shared<const EvalReport>(std::move(r).value());
    m_model->setReport(m_report);
    m_length->blockSignals(true);
    m_length->clear();
    for (auto len : m_report->config.gapLengths)
        m_length->addItem(
            QStringLiteral("%1 frames (%2 ms)")
                .arg(len)
                .arg(
                    m_report->frameRate > 0 ? 1000.0 * static_cast<double>(len) / m_report->frameRate : 0.0, 0, 'f', 0),
            static_cast<qlonglong>(len));
    m_length->blockSignals(false);
    m_model->setGapLength(m_report->config.gapLengths.front());
    QString s = tr("Done: %1 markers x %2 methods x %3 lengths, seed %4.")
                    .arg(m_model->rowCount())
                    .arg(m_model->columnCount())
                    .arg(m_report->config.gapLengths.size())
                    .arg(m_report->config.seed);
    for (const auto& cb : m_report->coBlanked) {
        QStringList others;
        for (const auto& l : cb.labels)
            others << QString::fromStdString(l);
        s += QStringLiteral("\n")
            + tr("%1 blanked with %2")
                  .arg(QString::fromStdString(cb.markerLabel),
                      others.isEmpty() ? tr("no other marker") : others.join(QStringLiteral(", ")));
    }
    for (const auto& w : m_report->warnings)
        s += QStringLiteral("\n") + QString::fromStdString(w);
    m_status->setText(s);
    if (m_model->rowCount() > 0 && m_model->columnCount() > 0)
        m_table->setCurrentIndex(m_model->index(0, 0));
    refreshPlots();
    emit finished(true);
}

void EvaluationWindow::fitTableHeight()
{
    // Natural height for up to kRows rows; more markers scroll.
    constexpr int kRows = 12;
    const int rows = m_model->rowCount();
    m_table->setVerticalScrollBarPolicy(rows > kRows ? Qt::ScrollBarAsNeeded : Qt::ScrollBarAlwaysOff);
    int h = 2 * m_table->frameWidth() + m_table->horizontalHeader()->sizeHint().height();
    for (int r = 0; r < std::min(rows, kRows); ++r)
        h += m_table->verticalHeader()->sectionSize(r) > 0 ? m_table->verticalHeader()->sectionSize(r)
                                                           : m_table->verticalHeader()->defaultSectionSize();
    if (m_table->horizontalHeader()->length() + m_table->verticalHeader()->sizeHint().width()
            + 2 * m_table->frameWidth()
        > m_table->width())
        h += m_table->horizontalScrollBar()->sizeHint().height();
    m_table->setFixedHeight(h);
}

void EvaluationWindow::resizeEvent(QResizeEvent* event)
{
    QDialog::resizeEvent(event);
    fitTableHeight(); // a narrower table may need its horizontal scroll bar
}

bool EvaluationWindow::legendBesideData() const
{
    const QRect plotArea = m_errorPlot->axisRect()->outerRect();
    const QRect legend = m_errorPlot->legend->outerRect();
    return m_errorPlot->legend->visible() && !legend.isEmpty() && !plotArea.intersects(legend);
}

QWidget* EvaluationWindow::errorPlotWidget() const
{
    return m_errorPlot;
}

QWidget* EvaluationWindow::gapPlotWidget() const
{
    return m_gapPlot;
}

int EvaluationWindow::errorGraphCount() const
{
    return m_errorPlot->graphCount();
}

MethodStyle EvaluationWindow::errorGraphStyle(int i) const
{
    if (i < 0 || i >= m_errorPlot->graphCount())
        return {};
    const QPen pen = m_errorPlot->graph(i)->pen();
    return { pen.color(), pen.style() };
}

void EvaluationWindow::refreshPlots()
{
    m_errorPlot->clearGraphs();
    if (!m_report || m_model->rowCount() == 0)
        return;
    const QModelIndex cur = m_table->currentIndex();
    const int row = cur.isValid() ? cur.row() : 0;
    const std::size_t marker = m_model->markerOfRow(row);
    const auto stat = static_cast<EvalTableModel::Statistic>(m_statistic->currentData().toInt());
    double ymax = 0;
    const MethodPalette& palette = MethodPalette::builtin();
    for (std::size_t mi = 0; mi < m_report->config.methods.size(); ++mi) {
        const EvalMethod& em = m_report->config.methods[mi];
        QCPGraph* g = m_errorPlot->addGraph();
        g->setName(QString::fromStdString(em.displayLabel()));
        // The method's own look (as in compare); a second entry of the same method (other
        // parameters) gets the next free style.
        bool again = false;
        for (std::size_t k = 0; k < mi; ++k)
            again = again || m_report->config.methods[k].id == em.id;
        const MethodStyle style = again ? MethodPalette::styleAt(palette.entries().size() + mi) : palette.style(em.id);
        QPen pen(style.color, 1.8);
        pen.setStyle(style.dash);
        g->setPen(pen);
        g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, style.color, 5));
        for (auto len : m_report->config.gapLengths) {
            const EvalStats* s = m_report->find(marker, mi, len);
            if (s && s->gaps > s->failures) {
                const double v = EvalTableModel::value(*s, stat);
                g->addData(static_cast<double>(len), v);
                ymax = std::max(ymax, v);
            }
        }
    }
    m_errorPlot->yAxis->setLabel(tr("%1 (%2)").arg(m_statistic->currentText(),
        QString::fromStdString(
            m_document->trial().markers.size() > marker ? m_document->trial().markers[marker].label : std::string())));
    m_errorPlot->xAxis->setRange(0, static_cast<double>(m_report->config.gapLengths.back()) * 1.05 + 1);
    m_errorPlot->yAxis->setRange(0, ymax * 1.1 + 0.1);
    m_errorPlot->replot();
}

void EvaluationWindow::onCellChanged()
{
    refreshPlots();
    const QModelIndex cur = m_table->currentIndex();
    if (cur.isValid())
        showGap(cur.row(), cur.column(), m_gapIndex->value() - 1);
}

void EvaluationWindow::showGap(int row, int column, int k)
{
    for (int c = 0; c < 3; ++c)
        while (m_gapPlot->graphCount() > 0)
            m_gapPlot->removeGraph(0);
    if (!m_report || row < 0 || row >= m_model->rowCount() || column < 0 || column >= m_model->columnCount()) {
        m_gapPlot->replot();
        return;
    }
    const std::size_t marker = m_model->markerOfRow(row);
    std::vector<const PunchedGapResult*> gaps;
    for (const auto& g : m_report->gaps)
        if (g.marker == marker && g.range.size() == m_model->gapLength())
            gaps.push_back(&g);
    m_gapIndex->blockSignals(true);
    m_gapIndex->setRange(1, std::max<int>(1, static_cast<int>(gaps.size())));
    m_gapIndex->blockSignals(false);
    if (gaps.empty() || k < 0 || k >= static_cast<int>(gaps.size())) {
        m_gapLabel->setText(tr("no punched gap of this length"));
        m_gapPlot->replot();
        return;
    }
    const PunchedGapResult& g = *gaps[static_cast<std::size_t>(k)];
    const MethodGapResult& mr = g.methods[static_cast<std::size_t>(column)];
    const Trial& t = m_document->trial();
    const Trajectory& traj = t.markers[marker].traj;
    const std::int64_t pad = std::max<std::int64_t>(20, g.range.size());
    const std::int64_t a = std::max<std::int64_t>(0, g.range.begin - pad);
    const std::int64_t b = std::min<std::int64_t>(static_cast<std::int64_t>(traj.frameCount()), g.range.end + pad);
    for (int c = 0; c < 3; ++c) {
        QCPAxisRect* rect = m_gapPlot->axisRect(c);
        QCPGraph* truth = m_gapPlot->addGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
        truth->setPen(QPen(QColor(0, 150, 0), 1.8));
        const auto& v = c == 0 ? traj.x : (c == 1 ? traj.y : traj.z);
        const auto& tv = c == 0 ? g.truthX : (c == 1 ? g.truthY : g.truthZ);
        for (std::int64_t f = a; f < b; ++f) {
            const auto i = static_cast<std::size_t>(f);
            double y = traj.isValid(f) ? v[i] : std::numeric_limits<double>::quiet_NaN();
            if (g.range.contains(f) && static_cast<std::size_t>(f - g.range.begin) < tv.size())
                y = tv[static_cast<std::size_t>(f - g.range.begin)];
            truth->addData(static_cast<double>(t.toFileFrame(f)), y);
        }
        QCPGraph* fill = m_gapPlot->addGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
        fill->setPen(QPen(QColor(220, 0, 0), 2.0));
        const auto& fv = c == 0 ? mr.x : (c == 1 ? mr.y : mr.z);
        for (std::size_t i = 0; i < fv.size(); ++i)
            fill->addData(static_cast<double>(t.toFileFrame(g.range.begin + static_cast<std::int64_t>(i))), fv[i]);
        truth->rescaleAxes();
        fill->rescaleValueAxis(true);
    }
    const QString method =
        QString::fromStdString(m_report->config.methods[static_cast<std::size_t>(column)].displayLabel());
    if (mr.filled)
        m_gapLabel->setText(tr("%1 frames %2-%3, %4: mean %5 mm, max %6 mm (green: truth, red: fill)")
                                .arg(QString::fromStdString(t.markers[marker].label))
                                .arg(t.toFileFrame(g.range.begin))
                                .arg(t.toFileFrame(g.range.end - 1))
                                .arg(method)
                                .arg(mr.meanMm, 0, 'f', 2)
                                .arg(mr.maxMm, 0, 'f', 2));
    else
        m_gapLabel->setText(tr("%1 refused: %2").arg(method, QString::fromStdString(mr.refusal)));
    for (const auto& cb : m_report->coBlanked)
        if (cb.marker == marker && !cb.labels.empty()) {
            QStringList others;
            for (const auto& l : cb.labels)
                others << QString::fromStdString(l);
            m_gapLabel->setText(m_gapLabel->text() + tr("; %1 missing too").arg(others.join(QStringLiteral(", "))));
        }
    m_gapPlot->replot();
}

void EvaluationWindow::selectCell(std::int64_t gapLength, int row, int column)
{
    const int i = m_length->findData(static_cast<qlonglong>(gapLength));
    if (i >= 0)
        m_length->setCurrentIndex(i);
    if (row >= 0 && row < m_model->rowCount() && column >= 0 && column < m_model->columnCount())
        m_table->setCurrentIndex(m_model->index(row, column));
    onCellChanged();
}

QString EvaluationWindow::baseName() const
{
    return safeName(QFileInfo(m_document->path()).completeBaseName());
}

QStringList EvaluationWindow::exportTo(const QString& folder)
{
    QStringList written;
    if (!m_report)
        return written;
    QDir dir(folder);
    // The same table as trajfill-cli evaluate --csv: one writer in core, written atomically.
    const QString csv = dir.filePath(baseName() + QStringLiteral("_evaluation.csv"));
    const std::string text = evaluationCsv(*m_report);
    if (writeFileAtomic(csv.toStdString(), std::as_bytes(std::span(text.data(), text.size()))))
        written << QFileInfo(csv).fileName();
    const QModelIndex cur = m_table->currentIndex();
    const int row = cur.isValid() ? cur.row() : 0;
    const QString marker = safeName(m_model->headerData(row, Qt::Vertical).toString());
    const QString errBase = dir.filePath(QStringLiteral("%1_%2_error_vs_length").arg(baseName(), marker));
    if (m_errorPlot->savePng(errBase + QStringLiteral(".png"), 900, 600))
        written << QFileInfo(errBase + QStringLiteral(".png")).fileName();
    if (m_errorPlot->savePdf(errBase + QStringLiteral(".pdf"), 900, 600))
        written << QFileInfo(errBase + QStringLiteral(".pdf")).fileName();
    if (cur.isValid()) {
        const QString method = safeName(m_model->headerData(cur.column(), Qt::Horizontal).toString());
        const QString gapBase =
            dir.filePath(QStringLiteral("%1_%2_%3_gap%4").arg(baseName(), marker, method).arg(m_gapIndex->value()));
        if (m_gapPlot->savePng(gapBase + QStringLiteral(".png"), 900, 700))
            written << QFileInfo(gapBase + QStringLiteral(".png")).fileName();
        if (m_gapPlot->savePdf(gapBase + QStringLiteral(".pdf"), 900, 700))
            written << QFileInfo(gapBase + QStringLiteral(".pdf")).fileName();
    }
    return written;
}

} // namespace trajfill::ui
