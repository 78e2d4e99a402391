// test_plot_panel.cpp - the Plots panel as a student sees it: one axis group per unit, readable ticks,
// legends beside (not over) the curves, wheel zoom / drag pan of time, the timeline cursor, and the
// redraw cost with live data (figures printed, not asserted).
#include <gtest/gtest.h>

#include <QElapsedTimer>
#include <QTest>

#include <qcustomplot.h>

#include <cmath>
#include <cstdio>
#include <tuple>

#include "gui/plot_panel.h"
#include "gui_test_support.h"

namespace ks::app {
namespace {

/** A run of `seconds` at the robot's 80 ms period: bumps toggle, wheels at ±110 mm/s, a turn angle. */
std::vector<ks::sim::TraceRow> makeRows(double seconds, double period_s = 0.08)
{
    std::vector<ks::sim::TraceRow> rows;
    for (uint32_t i = 0; i * period_s <= seconds; ++i) {
        ks::sim::TraceRow r;
        r.tick = i;
        r.t_s = i * period_s;
        r.sensors.bumps_wheelDrops.bumpLeft = (i / 25) % 2;
        r.leftCmd_mm_s = (i / 40) % 2 ? 110 : -110;
        r.rightCmd_mm_s = 110;
        r.netAngle = int32_t(std::lround(90 * std::sin(r.t_s / 3)));
        r.netDistance = int32_t(i * 7);
        rows.push_back(r);
    }
    return rows;
}

struct AppFirst {
    AppFirst() { test::ensureApp(); }
};

/** A shown panel on `rows` (replotted once); `plot` is null when the panel draws without QCustomPlot. */
struct Shown : AppFirst {
    PlotPanel panel;
    QCustomPlot *plot = nullptr;
    explicit Shown(const std::vector<ks::sim::TraceRow> *rows)
    {
        panel.resize(900, 420);
        panel.show();
        plot = panel.findChild<QCustomPlot *>();
        panel.setRows(rows);
        if (plot)
            replot();
    }
    void replot()
    {
        ASSERT_NE(plot, nullptr);
        plot->replot(QCustomPlot::rpImmediateRefresh);
    }
    /** The axis rect holding a graph named `name`. */
    QCPAxisRect *rectOf(const QString &name) const
    {
        for (int i = 0; i < plot->graphCount(); ++i)
            if (plot->graph(i)->name() == name)
                return plot->graph(i)->keyAxis()->axisRect();
        return nullptr;
    }
};

/** A tick step is "nice" when it is 1, 2, 2.5 or 5 times a power of ten. */
bool niceStep(double step)
{
    const double mag = std::pow(10.0, std::floor(std::log10(step)));
    const double m = step / mag;
    for (double ok : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (std::abs(m - ok) < 1e-6)
            return true;
    return false;
}

TEST(PlotPanel, BumpsWheelSpeedsAndDegreesGetTheirOwnAxisWithNiceTicks)
{
    const auto rows = makeRows(30);
    Shown s(&rows);
    ASSERT_NE(s.plot, nullptr) << "the Plots panel is not drawn with QCustomPlot";
    ASSERT_TRUE(s.panel.setSignalVisible(QStringLiteral("netDistance"), false));
    ASSERT_TRUE(s.panel.setSignalVisible(QStringLiteral("bumpLeft"), true));
    ASSERT_TRUE(s.panel.setSignalVisible(QStringLiteral("*pLeftWheelSpeed"), true));
    ASSERT_TRUE(s.panel.setSignalVisible(QStringLiteral("*pRightWheelSpeed"), true));
    s.replot();
    EXPECT_EQ(s.plot->axisRectCount(), 3) << "one axis group per unit: on/off, deg, mm/s";
    QCPAxisRect *bumps = s.rectOf(QStringLiteral("bumpLeft"));
    QCPAxisRect *speed = s.rectOf(QStringLiteral("*pLeftWheelSpeed"));
    QCPAxisRect *angle = s.rectOf(QStringLiteral("netAngle"));
    ASSERT_TRUE(bumps && speed && angle);
    EXPECT_NE(bumps, speed);
    EXPECT_NE(bumps, angle);
    EXPECT_NE(speed, angle);
    EXPECT_EQ(speed, s.rectOf(QStringLiteral("*pRightWheelSpeed"))) << "both wheel speeds share the mm/s axis";
    // The 0/1 bumps use their own small scale; ±110 mm/s its own.
    const QCPRange b = bumps->axis(QCPAxis::atLeft)->range();
    EXPECT_GE(b.lower, -0.5);
    EXPECT_LE(b.upper, 1.5);
    const QCPRange v = speed->axis(QCPAxis::atLeft)->range();
    EXPECT_LE(v.lower, -110);
    EXPECT_GE(v.upper, 110);
    EXPECT_LT(v.size(), 300) << "the mm/s axis is fitted to the data";
    EXPECT_EQ(speed->axis(QCPAxis::atLeft)->label(), QStringLiteral("mm/s"));
    EXPECT_EQ(angle->axis(QCPAxis::atLeft)->label(), QStringLiteral("deg"));
    // Ticks are round numbers (not 57.33).
    for (QCPAxisRect *rect : {speed, angle, bumps}) {
        for (QCPAxis *axis : {rect->axis(QCPAxis::atLeft), rect->axis(QCPAxis::atBottom)}) {
            const QVector<double> ticks = axis->tickVector();
            ASSERT_GE(ticks.size(), 2) << axis->label().toStdString();
            const double step = ticks[1] - ticks[0];
            EXPECT_TRUE(niceStep(step)) << axis->label().toStdString() << " step " << step;
            for (double t : ticks)
                EXPECT_NEAR(std::remainder(t, step), 0.0, 1e-6 * step) << axis->label().toStdString() << " tick " << t;
        }
    }
}

TEST(PlotPanel, TheLegendsAreBesideTheCurvesNotOverThem)
{
    const auto rows = makeRows(30);
    Shown s(&rows);
    ASSERT_NE(s.plot, nullptr);
    s.panel.setSignalVisible(QStringLiteral("bumpLeft"), true);
    s.panel.setSignalVisible(QStringLiteral("*pLeftWheelSpeed"), true);
    s.replot();
    int legends = 0;
    const QList<QCPLayoutElement *> elements = s.plot->plotLayout()->elements(true);
    for (QCPLayoutElement *e : elements) {
        auto *legend = qobject_cast<QCPLegend *>(e);
        if (!legend || !legend->visible() || legend->itemCount() == 0)
            continue;
        ++legends;
        for (QCPAxisRect *rect : s.plot->axisRects())
            EXPECT_FALSE(legend->outerRect().intersects(rect->rect()))
                << "a legend covers the curves of an axis group";
        EXPECT_GE(legend->outerRect().width(), 40) << "legend texts have room";
        EXPECT_LE(legend->outerRect().width(), s.plot->width() / 4) << "the curves get most of the width";
        // A legend names exactly the curves of the group beside it.
        QCPAxisRect *beside = nullptr;
        for (int i = 0; i < legend->itemCount(); ++i) {
            auto *item = qobject_cast<QCPPlottableLegendItem *>(legend->item(i));
            ASSERT_NE(item, nullptr);
            QCPAxisRect *rect = item->plottable()->keyAxis()->axisRect();
            EXPECT_TRUE(!beside || beside == rect) << item->plottable()->name().toStdString() << " is in another group's legend";
            beside = rect;
        }
        int graphsThere = 0;
        for (int i = 0; i < s.plot->graphCount(); ++i)
            graphsThere += s.plot->graph(i)->keyAxis()->axisRect() == beside;
        EXPECT_EQ(legend->itemCount(), graphsThere);
        EXPECT_NEAR(legend->outerRect().center().y(), beside->rect().center().y(), beside->outerRect().height() / 2.0)
            << "the legend sits beside its group";
    }
    EXPECT_EQ(legends, s.plot->axisRectCount()) << "each group has its legend";
}

TEST(PlotPanel, TheWheelZoomsTimeADragScrollsBackAndADoubleClickFollowsAgain)
{
    const auto rows = makeRows(120);
    Shown s(&rows);
    ASSERT_NE(s.plot, nullptr);
    s.replot();
    QCPAxisRect *rect = s.rectOf(QStringLiteral("netAngle"));
    ASSERT_NE(rect, nullptr);
    QCPAxis *time = rect->axis(QCPAxis::atBottom);
    EXPECT_NEAR(time->range().upper, rows.back().t_s, 1e-6) << "the newest row is at the right edge";
    EXPECT_NEAR(s.panel.window_s(), 20.0, 1e-9);

    const QPoint centre = rect->rect().center();
    QWheelEvent wheel(QPointF(centre), QPointF(s.plot->mapToGlobal(centre)), QPoint(), QPoint(0, 240), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(s.plot, &wheel);
    s.replot();
    EXPECT_LT(s.panel.window_s(), 18.0) << "the wheel zooms the time axis in";
    EXPECT_TRUE(s.panel.followsLatest()) << "a zoom keeps the newest row in view";
    EXPECT_NEAR(time->range().upper, rows.back().t_s, 1e-6);

    // Drag to the right: the view goes back in time and stays there.
    QTest::mousePress(s.plot, Qt::LeftButton, Qt::NoModifier, centre);
    QMouseEvent move(QEvent::MouseMove, QPointF(centre + QPoint(200, 0)), QPointF(s.plot->mapToGlobal(centre + QPoint(200, 0))),
                     Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(s.plot, &move);
    QTest::mouseRelease(s.plot, Qt::LeftButton, Qt::NoModifier, centre + QPoint(200, 0));
    s.replot();
    EXPECT_FALSE(s.panel.followsLatest());
    EXPECT_LT(time->range().upper, rows.back().t_s - 1.0) << "the drag scrolled back";
    // All groups keep one time range.
    s.panel.setSignalVisible(QStringLiteral("bumpLeft"), true);
    s.replot();
    for (QCPAxisRect *r : s.plot->axisRects())
        EXPECT_NEAR(r->axis(QCPAxis::atBottom)->range().upper, s.rectOf(QStringLiteral("netAngle"))->axis(QCPAxis::atBottom)->range().upper, 1e-9);

    QTest::mouseDClick(s.plot, Qt::LeftButton, Qt::NoModifier, s.rectOf(QStringLiteral("netAngle"))->rect().center());
    s.replot();
    EXPECT_TRUE(s.panel.followsLatest());
    EXPECT_NEAR(s.rectOf(QStringLiteral("netAngle"))->axis(QCPAxis::atBottom)->range().upper, rows.back().t_s, 1e-6);
}

TEST(PlotPanel, TheViewFollowsTheTimelineCursor)
{
    const auto rows = makeRows(120);
    Shown s(&rows);
    ASSERT_NE(s.plot, nullptr);
    s.replot();
    s.panel.setCursorTime(7.0);   // scrubbed far back: outside the 100..120 s window
    s.replot();
    for (QCPAxisRect *rect : s.plot->axisRects()) {
        const QCPRange r = rect->axis(QCPAxis::atBottom)->range();
        EXPECT_TRUE(r.contains(7.0)) << "the cursor's moment is in view: " << r.lower << ".." << r.upper;
    }
    int lines = 0;
    for (int i = 0; i < s.plot->itemCount(); ++i) {
        auto *line = qobject_cast<QCPItemStraightLine *>(s.plot->item(i));
        if (line && line->visible()) {
            ++lines;
            EXPECT_NEAR(line->point1->coords().x(), 7.0, 1e-9);
        }
    }
    EXPECT_EQ(lines, s.plot->axisRectCount()) << "a cursor line in every group";
    s.panel.setCursorTime(-1);   // back to the latest tick
    s.replot();
    EXPECT_NEAR(s.plot->axisRect(0)->axis(QCPAxis::atBottom)->range().upper, rows.back().t_s, 1e-6);
}

TEST(PlotPanel, ARewindOrANewRunReplotsFromItsRows)
{
    auto rows = makeRows(30);
    Shown s(&rows);
    ASSERT_NE(s.plot, nullptr);
    s.replot();
    ASSERT_GT(s.plot->graphCount(), 0);
    EXPECT_EQ(s.plot->graph(0)->dataCount(), int(rows.size()));
    rows.resize(100);   // rowsTruncated
    s.panel.rowsChanged();
    EXPECT_EQ(s.plot->graph(0)->dataCount(), 100);
    rows = makeRows(40, 0.05);   // another run, more rows than before
    s.panel.rowsChanged();
    EXPECT_EQ(s.plot->graph(0)->dataCount(), int(rows.size()));
    EXPECT_NEAR(s.plot->graph(0)->data()->at(1)->key, 0.05, 1e-9) << "the old run's points are gone";
    rows.clear();
    s.panel.rowsChanged();
    EXPECT_EQ(s.plot->graph(0)->dataCount(), 0);
}

// Live data: rows arrive in batches as the worker publishes them, the panel replots once per batch.
// Prints the redraw cost per second of simulated data (no timing assertion: 2 loaded cores).
TEST(PlotPanel, LiveDataRedrawCostPerSecondOfData)
{
    std::vector<ks::sim::TraceRow> rows;
    Shown s(&rows);
    ASSERT_NE(s.plot, nullptr);
    s.panel.resize(900, 300);   // about the Plots dock at 1280x720
    for (const char *name : {"bumpLeft", "*pLeftWheelSpeed", "*pRightWheelSpeed"})
        s.panel.setSignalVisible(QLatin1String(name), true);
    const auto all = makeRows(600);
    // x1: one row per batch (the 80 ms period); x10 and max: 10 and 120 rows per batch.
    for (const auto &[label, perBatch, history_s] : {std::tuple{"x1", 1, 60.0}, std::tuple{"x10", 10, 600.0},
                                                     std::tuple{"max", 120, 600.0}}) {
        rows.clear();
        s.panel.rowsChanged();
        qint64 ns = 0;
        int replots = 0;
        QElapsedTimer clock;
        for (size_t i = 0; i < all.size() && all[i].t_s <= history_s; i += size_t(perBatch)) {
            for (size_t j = i; j < std::min(all.size(), i + size_t(perBatch)); ++j)
                rows.push_back(all[j]);
            clock.start();
            s.panel.rowsChanged();
            s.plot->replot(QCustomPlot::rpImmediateRefresh);
            ns += clock.nsecsElapsed();
            ++replots;
        }
        ASSERT_EQ(s.plot->graph(0)->dataCount(), int(rows.size()));
        const double data_s = rows.back().t_s;
        std::printf("[plot bench] %s: %zu rows (%.0f s of data, %d curves in %d groups, 900x300 px), %d replots, "
                    "%.2f ms per replot, %.1f ms of redraw per second of data\n",
                    label, rows.size(), data_s, s.plot->graphCount(), s.plot->axisRectCount(), replots,
                    ns / 1e6 / replots, ns / 1e6 / data_s);
        RecordProperty(std::string("ms_per_replot_") + label, std::to_string(ns / 1e6 / replots));
    }
}

} // namespace
} // namespace ks::app
