// SPDX-License-Identifier: GPL-3.0-or-later
// The trace plots: what TraceSeries computes (no widget), the one method palette, and how the
// plot's axes answer real wheel and mouse events.
#include "document.h"
#include "plot/trace_plot_widget.h"
#include "plot/trace_series.h"
#include "style/method_palette.h"
#include "trial_builders.h"
#include "ui_test_support.h"

#include <trajfill/fill/fill_method.h>

#include <QWheelEvent>
#include <QtTest>

#include <cmath>
#include <set>

using namespace trajfill;
using namespace trajfill::ui;

namespace {

bool isNaN(double v)
{
    return std::isnan(v);
}

/// The y range the series gives for what the plot shows now.
std::pair<double, double> expectedY(const TracePlotWidget& plot, int axis)
{
    const auto [lo, hi] = plot.visibleFrames();
    const auto r = plot.series().yRange(axis, lo, hi);
    return r ? *r : std::make_pair(0.0, 0.0);
}

bool sameRange(std::pair<double, double> a, std::pair<double, double> b)
{
    const double tol = 1e-6 * std::max(1.0, std::abs(a.second - a.first));
    return std::abs(a.first - b.first) <= tol && std::abs(a.second - b.second) <= tol;
}

QString show(std::pair<double, double> r)
{
    return QStringLiteral("[%1, %2]").arg(r.first).arg(r.second);
}

void wheel(QWidget* w, QPoint at, int steps)
{
    QWheelEvent e(QPointF(at), QPointF(w->mapToGlobal(at)), QPoint(), QPoint(0, 120 * steps), Qt::NoButton,
        Qt::NoModifier, Qt::NoScrollPhase, false);
    QCoreApplication::sendEvent(w, &e);
}

FillOutcome outcome(std::size_t marker, FrameRange r, double value)
{
    FillOutcome o;
    o.patch.marker = marker;
    o.patch.range = r;
    const auto n = static_cast<std::size_t>(r.size());
    o.patch.x.assign(n, value);
    o.patch.y.assign(n, value);
    o.patch.z.assign(n, value);
    o.patch.valid.assign(n, 1);
    return o;
}

double hueDistance(double a, double b)
{
    const double d = std::fmod(std::abs(a - b), 360.0);
    return std::min(d, 360.0 - d);
}

} // namespace

class PlotTest : public QObject
{
    Q_OBJECT
private slots:
    void initTestCase() { test::isolateSettings(); }

    // --- TraceSeries, without any widget -------------------------------------------------

    void seriesBreaksAtGapsAndFills()
    {
        Trial t = test::makeHelix(100, 2);
        test::punch(t, 0, 10, 15);
        test::punch(t, 0, 40, 60);
        test::punch(t, 0, 61, 70); // frame 60 is measured alone between two gaps
        FillRecord rec;
        rec.marker = "M1";
        rec.range = { 80, 85 }; // filled earlier: valid, drawn dashed
        t.fills.push_back(rec);
        TraceSeries s;
        s.setTrace(&t, 0);
        QVERIFY(s.hasMarker());
        const SeriesCurve& m = s.measured(0);
        QCOMPARE(m.size(), std::size_t(100));
        QCOMPARE(m.keys.front(), 1.0); // the file's frame numbers
        QCOMPARE(m.keys.back(), 100.0);
        for (std::size_t f = 0; f < 100; ++f) {
            const bool broken =
                (f >= 10 && f < 15) || (f >= 40 && f < 60) || (f >= 61 && f < 70) || (f >= 80 && f < 85);
            QVERIFY2(isNaN(m.values[f]) == broken, qPrintable(QStringLiteral("frame %1").arg(f)));
            if (!broken)
                QCOMPARE(m.values[f], t.markers[0].traj.x[f]);
        }
        // The fill joins the measured frame either side and nothing else.
        const SeriesCurve& fill = s.filled(1);
        QCOMPARE(fill.size(), std::size_t(100));
        for (std::size_t f = 0; f < 100; ++f)
            QVERIFY2(isNaN(fill.values[f]) == (f < 79 || f > 85), qPrintable(QStringLiteral("frame %1").arg(f)));
        QCOMPARE(fill.values[82], t.markers[0].traj.y[82]);
        // The lone sample is a dot.
        QCOMPARE(s.isolated(2).size(), std::size_t(1));
        QCOMPARE(s.isolated(2).keys[0], 61.0);
        QCOMPARE(s.isolated(2).values[0], t.markers[0].traj.z[60]);
        QCOMPARE(s.gapBands(), (std::vector<FrameRange> { { 10, 15 }, { 40, 60 }, { 61, 70 } }));
        QCOMPARE(s.fillBands(), (std::vector<FrameRange> { { 80, 85 } }));

        // The other marker: no break, no fill, no band.
        s.setTrace(&t, 1);
        QCOMPARE(s.measured(0).finiteCount(), std::size_t(100));
        QVERIFY(s.filled(0).empty());
        QVERIFY(s.gapBands().empty() && s.fillBands().empty());
        // No marker: nothing.
        s.setTrace(&t, -1);
        QVERIFY(!s.hasMarker());
        QVERIFY(s.measured(0).empty());
    }

    void seriesPreviewJoinsNeighboursWithBandAndContext()
    {
        Trial t = test::makeHelix(100, 2);
        test::punch(t, 0, 20, 30);
        TraceSeries s;
        s.setTrace(&t, 0);
        FillOutcome o = outcome(0, { 20, 30 }, 42.0);
        o.estimate = FillEstimate { 2.5, 0.5, 10, {} };
        o.contextFrames = { 31, 19, 18 };
        s.setPreview(&o);
        QVERIFY(s.previewShown());
        QCOMPARE(s.preview(0).size(), std::size_t(12)); // 10 filled + the two frames it joins
        QCOMPARE(s.preview(0).keys.front(), 20.0); // frame 19 (file frame 20)
        QCOMPARE(s.preview(0).values.front(), t.markers[0].traj.x[19]);
        QCOMPARE(s.preview(0).values[1], 42.0);
        QCOMPARE(s.bandHalfWidth(), 2.5);
        QCOMPARE(s.bandUpper(1).size(), std::size_t(10));
        QCOMPARE(s.bandUpper(1).values[0], 44.5);
        QCOMPARE(s.bandLower(1).values[0], 39.5);
        QCOMPARE(s.context(0).keys, (std::vector<double> { 19.0, 20.0, 32.0 })); // sorted
        // In metres the band is the same 2.5 mm.
        t.units = "m";
        s.refresh();
        QCOMPARE(s.bandHalfWidth(), 0.0025);
        // A preview of another marker is not drawn on this one.
        s.setTrace(&t, 1);
        QVERIFY(!s.previewShown());
        QVERIFY(s.preview(0).empty());
        QCOMPARE(s.bandHalfWidth(), 0.0);
    }

    void seriesYRangeFollowsVisibleFrames()
    {
        Trial t = test::makeHelix(400, 1);
        test::punch(t, 0, 200, 210);
        TraceSeries s;
        s.setTrace(&t, 0);
        const auto& x = t.markers[0].traj.x;
        // Frames 0..49: the measured samples there, plus the margin.
        {
            const auto r = s.yRange(0, 0.0, 49.0);
            QVERIFY(r);
            const double mn = *std::min_element(x.begin(), x.begin() + 50);
            const double mx = *std::max_element(x.begin(), x.begin() + 50);
            const double pad = (mx - mn) * TraceSeries::kYMargin;
            QVERIFY2(sameRange(*r, { mn - pad, mx + pad }), qPrintable(show(*r)));
        }
        // A preview far off the measured values (and its band) widens the range where it is in view...
        FillOutcome o = outcome(0, { 200, 210 }, 900.0);
        o.estimate = FillEstimate { 5.0, 1.0, 10, {} };
        s.setPreview(&o);
        const auto near = s.yRange(0, 190.0, 220.0);
        QVERIFY(near && near->second >= 905.0 && near->first < 200.0);
        // ... and not where it is not.
        const auto far = s.yRange(0, 0.0, 49.0);
        QVERIFY(far && far->second < 200.0);
        // An overlay (the compare view) counts too.
        TraceOverlay ov;
        ov.name = QStringLiteral("m");
        ov.range = { 200, 210 };
        ov.x.assign(10, -800.0);
        ov.y.assign(10, 0.0);
        ov.z.assign(10, 0.0);
        s.setOverlays({ ov });
        const auto both = s.yRange(0, 190.0, 220.0);
        QVERIFY(both && both->first <= -800.0 && both->second >= 905.0);
        // A flat stretch still gets a 1 mm window, not a zero-height axis.
        Trial flat = test::makeTrial(50, { "F" }, [](std::size_t, std::size_t) {
            return std::array<double, 3> { 5, 5, 5 };
        });
        TraceSeries fs;
        fs.setTrace(&flat, 0);
        const auto fr = fs.yRange(2, 0.0, 49.0);
        QVERIFY(fr);
        QVERIFY2(std::abs(fr->second - fr->first - 1.0) < 1e-9 && fr->first < 5.0 && fr->second > 5.0,
            qPrintable(show(*fr)));
        // Nothing measured in view: no range.
        Trial holey = test::makeHelix(100, 1);
        test::punch(holey, 0, 0, 60);
        TraceSeries hs;
        hs.setTrace(&holey, 0);
        QVERIFY(!hs.yRange(0, 10.0, 40.0));
    }

    void seriesMissingStripAndEvents()
    {
        Trial t = test::makeHelix(100, 3);
        test::punch(t, 0, 10, 20);
        test::punch(t, 1, 15, 20);
        const std::vector<double> bins = TraceSeries::missingStrip(t);
        QCOMPARE(bins.size(), std::size_t(100)); // one bin per frame when it fits
        QCOMPARE(bins[12], 1.0 / 3.0);
        QCOMPARE(bins[17], 2.0 / 3.0);
        QCOMPARE(bins[50], 0.0);
        QCOMPARE(TraceSeries::stripValueAt(bins, 100, 17), 2.0 / 3.0);
        // Fewer bins than frames: each bin is its worst frame.
        const std::vector<double> coarse = TraceSeries::missingStrip(t, 10);
        QCOMPARE(coarse.size(), std::size_t(10));
        QCOMPARE(coarse[1], 2.0 / 3.0);
        QCOMPARE(coarse[2], 0.0);
        QCOMPARE(TraceSeries::stripValueAt(coarse, 100, 15), 2.0 / 3.0);
        QCOMPARE(TraceSeries::stripValueAt(coarse, 100, 100), 0.0); // out of the trial

        t.events.push_back(Event { "Foot Strike", "Left", "", 0.5, "" });
        t.events.push_back(Event { "Foot Off", "Right", "", 0.8, "" });
        t.events.push_back(Event { "Foot Off", "Right", "", 5.0, "" }); // after the trial
        const auto marks = TraceSeries::eventMarks(t);
        QCOMPARE(marks.size(), std::size_t(2));
        QCOMPARE(marks[0].key, 51.0);
        QVERIFY(marks[0].left);
        QCOMPARE(marks[0].tag, QStringLiteral("LFS"));
        QCOMPARE(marks[1].tag, QStringLiteral("RFO"));
        QVERIFY(!marks[1].left);
    }

    void gapZoomContextScalesWithTheGap()
    {
        // 250 Hz: the old 1 s of context each side made a 1-frame gap 1/501 of the view.
        Trial t = test::makeHelix(5000, 1, 250.0);
        auto share = [&](FrameRange g) {
            const auto [lo, hi] = TraceSeries::gapZoomRange(t, g);
            return static_cast<double>(g.size()) / (hi - lo);
        };
        // 1 frame: 10 frames each side (21 in view).
        auto [lo, hi] = TraceSeries::gapZoomRange(t, { 1000, 1001 });
        QCOMPARE(lo, 1001.0 - 0.5 - 10.0);
        QCOMPARE(hi, 1002.0 - 0.5 + 10.0);
        QVERIFY(share({ 1000, 1001 }) >= 1.0 / 21.0 - 1e-12);
        // 60 frames: 3 x 60 each side, the gap a seventh of the view.
        std::tie(lo, hi) = TraceSeries::gapZoomRange(t, { 2000, 2060 });
        QCOMPARE(lo, 2001.0 - 0.5 - 180.0);
        QCOMPARE(hi, 2061.0 - 0.5 + 180.0);
        QCOMPARE(share({ 2000, 2060 }), 1.0 / 7.0);
        // Capped at the trial's ends.
        std::tie(lo, hi) = TraceSeries::gapZoomRange(t, { 2, 5 });
        QCOMPARE(lo, 0.5); // file frame 1 - 0.5
        QCOMPARE(hi, 6.0 - 0.5 + 10.0);
        // A 2000-frame gap (8 s): its own length each side, not 3 x (the 2 s cap is shorter).
        std::tie(lo, hi) = TraceSeries::gapZoomRange(t, { 1000, 3000 });
        QCOMPARE(lo, 0.5); // clamped to the trial start
        QCOMPARE(hi, 3001.0 - 0.5 + 2000.0);
        // A 200-frame gap: capped at 2 s = 500 frames each side, not 600.
        std::tie(lo, hi) = TraceSeries::gapZoomRange(t, { 2000, 2200 });
        QCOMPARE(lo, 2001.0 - 0.5 - 500.0);
        QCOMPARE(hi, 2201.0 - 0.5 + 500.0);
        std::tie(lo, hi) = TraceSeries::gapZoomRange(t, { 4990, 5000 });
        QCOMPARE(hi, 5000.5);
        QCOMPARE(lo, 4991.0 - 0.5 - 30.0);
    }

    // --- One palette for every fill method --------------------------------------------------

    void paletteGivesEveryMethodItsOwnLook()
    {
        const MethodPalette& p = MethodPalette::builtin();
        const auto& methods = builtinFillMethods().methods();
        QCOMPARE(p.entries().size(), methods.size());
        std::set<std::pair<QRgb, int>> pairs;
        std::set<QRgb> colours;
        for (const auto& m : methods) {
            const MethodStyle s = p.style(m->id());
            QVERIFY(pairs.insert({ s.color.rgb(), static_cast<int>(s.dash) }).second);
            QVERIFY2(colours.insert(s.color.rgb()).second, m->id().c_str()); // its own colour, too
            // Never green (the measured trace) or red (the preview), not even close in hue.
            if (s.color.hsvSaturationF() > 0.2 && s.color.valueF() > 0.2) {
                const double hue = s.color.hsvHueF() * 360.0;
                QVERIFY2(hueDistance(hue, 120.0) > 40.0,
                    qPrintable(QStringLiteral("%1 hue %2").arg(m->id().c_str()).arg(hue)));
                QVERIFY2(hueDistance(hue, 0.0) > 25.0,
                    qPrintable(QStringLiteral("%1 hue %2").arg(m->id().c_str()).arg(hue)));
            }
            QCOMPARE(p.pen(m->id()).color(), s.color);
            QCOMPARE(p.pen(m->id()).style(), s.dash);
        }
        // The sequence stays distinct well past the registry (plug-ins, variants).
        std::set<std::pair<QRgb, int>> many;
        const std::size_t n = MethodPalette::colourCount() * 4;
        for (std::size_t k = 0; k < n; ++k) {
            const MethodStyle s = MethodPalette::styleAt(k);
            QVERIFY(many.insert({ s.color.rgb(), static_cast<int>(s.dash) }).second);
        }
        // An unknown id still gets a stable style.
        QVERIFY(p.style("not-a-method") == p.style("not-a-method"));
    }

    // --- The widget: real wheel and mouse events --------------------------------------------

    void yFollowsWheelZoomAndPan()
    {
        Document doc;
        doc.setTrial(test::makeHelix(2000, 1), QStringLiteral("helix"));
        TracePlotWidget plot(&doc);
        plot.resize(1000, 800);
        plot.show();
        QVERIFY(QTest::qWaitForWindowExposed(&plot));
        plot.setMarker(0);
        plot.fitView();
        QWidget* w = plot.plotWidget();
        const auto whole = plot.valueRange(0);
        const auto wholeZ = plot.valueRange(2);
        QVERIFY2(sameRange(whole, expectedY(plot, 0)), qPrintable(show(whole)));
        // Wheel over the x plot's data: the time axis zooms about the pointer...
        const QPoint at(plot.pixelOf(300, 0).x(), plot.plotRectOf(0).center().y());
        for (int i = 0; i < 12; ++i)
            wheel(w, at, 1);
        const auto [lo, hi] = plot.visibleFrames();
        QVERIFY2(hi - lo < 400 && lo < 300 && hi > 300, qPrintable(show({ lo, hi })));
        // ... and every y axis follows the frames now in view.
        for (int c = 0; c < 3; ++c)
            QVERIFY2(sameRange(plot.valueRange(c), expectedY(plot, c)),
                qPrintable(QStringLiteral("axis %1: %2, expected %3")
                               .arg(c)
                               .arg(show(plot.valueRange(c)), show(expectedY(plot, c)))));
        // z rises along the helix: a seventh of the trial spans a seventh of its z.
        QVERIFY(plot.valueRange(2).second - plot.valueRange(2).first < 0.5 * (wholeZ.second - wholeZ.first));
        QVERIFY(!plot.yZoomedByUser());

        // Pan: drag the plot to the left; y follows again.
        const auto before = plot.valueRange(2);
        const QPoint from = plot.plotRectOf(1).center();
        QTest::mousePress(w, Qt::LeftButton, Qt::NoModifier, from);
        QTest::mouseMove(w, from - QPoint(300, 0));
        QTest::mouseRelease(w, Qt::LeftButton, Qt::NoModifier, from - QPoint(300, 0));
        const auto [plo, phi] = plot.visibleFrames();
        QVERIFY2(plo > lo + 20, qPrintable(show({ plo, phi })));
        QVERIFY(!sameRange(plot.valueRange(2), before)); // z rises along the helix
        for (int c = 0; c < 3; ++c)
            QVERIFY(sameRange(plot.valueRange(c), expectedY(plot, c)));
    }

    void wheelOverYAxisZoomsYUntilFit()
    {
        Document doc;
        doc.setTrial(test::makeHelix(2000, 1), QStringLiteral("helix"));
        TracePlotWidget plot(&doc);
        plot.resize(1000, 800);
        plot.show();
        QVERIFY(QTest::qWaitForWindowExposed(&plot));
        plot.setMarker(0);
        plot.fitView();
        QWidget* w = plot.plotWidget();
        const auto frames = plot.visibleFrames();
        const auto y0 = plot.valueRange(1);
        // Over the y plot's axis (left of its data area): y zooms, time does not.
        const QRect r = plot.plotRectOf(1);
        wheel(w, QPoint(r.left() - 15, r.center().y()), 3);
        const auto y1 = plot.valueRange(1);
        QVERIFY2(y1.second - y1.first < 0.8 * (y0.second - y0.first), qPrintable(show(y1) + show(y0)));
        QCOMPARE(plot.visibleFrames(), frames);
        QVERIFY(plot.yZoomedByUser());
        QVERIFY(sameRange(plot.valueRange(0), expectedY(plot, 0))); // the other plots untouched
        // Now zooming time leaves the user's y alone.
        wheel(w, plot.plotRectOf(0).center(), 5);
        QVERIFY(plot.visibleFrames() != frames);
        QVERIFY(sameRange(plot.valueRange(1), y1));
        // Fit (F) hands y back to the data.
        plot.fitView();
        QVERIFY(!plot.yZoomedByUser());
        QVERIFY(sameRange(plot.valueRange(1), expectedY(plot, 1)));
        wheel(w, QPoint(r.left() - 15, r.center().y()), -2);
        QVERIFY(plot.yZoomedByUser());
        plot.zoomToFrames({ 500, 510 }); // Z too
        QVERIFY(!plot.yZoomedByUser());
        QVERIFY(sameRange(plot.valueRange(1), expectedY(plot, 1)));
    }

    void previewAndOverlaysStayInView()
    {
        Document doc;
        Trial t = test::makeHelix(2000, 1);
        test::punch(t, 0, 1000, 1100);
        doc.setTrial(std::move(t), QStringLiteral("helix"));
        TracePlotWidget plot(&doc);
        plot.resize(1000, 800);
        plot.show();
        QVERIFY(QTest::qWaitForWindowExposed(&plot));
        plot.setMarker(0);
        plot.zoomToFrames({ 1000, 1100 });
        // A long previewed gap that strays far from the measured values stays on the plot.
        const FillOutcome o = outcome(0, { 1000, 1100 }, 5000.0);
        plot.setPreview(&o);
        QVERIFY(plot.valueRange(0).second > 5000.0);
        // So does every compare overlay, after the y axes followed a zoom.
        TracePlotWidget::Overlay ov;
        ov.name = QStringLiteral("far");
        ov.color = Qt::blue;
        ov.range = { 1000, 1100 };
        ov.x.assign(100, -3000.0);
        ov.y.assign(100, -3000.0);
        ov.z.assign(100, -3000.0);
        plot.setOverlays({ ov });
        for (int c = 0; c < 3; ++c) {
            const auto r = plot.valueRange(c);
            QVERIFY2(r.first < -3000.0 && r.second > 5000.0, qPrintable(show(r)));
        }
        QCOMPARE(plot.series().overlays().size(), std::size_t(1));
        QCOMPARE(plot.series().overlay(0, 1).size(), std::size_t(102)); // joined to both neighbours
    }
};

QTEST_MAIN(PlotTest)
#include "plot_test.moc"
