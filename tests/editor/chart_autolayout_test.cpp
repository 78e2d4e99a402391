// chart_autolayout_test.cpp - the Graphviz auto layout and the readable diagram (offscreen):
// no label over a state, a superstate title or another label on the bundled charts; superstates
// around their children; hand layouts kept; long guards wrapped and elided, full text on hover;
// the chart opens fitted.
#include "chart_autolayout.h"
#include "chart_editor.h"
#include "chart_geometry.h"
#include "chart_scene.h"

#include "ks/editor/chart_file.h"
#include "ks/editor/chart_layout.h"

#include <QAction>
#include <QApplication>
#include <QFile>
#include <QFontMetricsF>
#include <QGraphicsItem>
#include <QGraphicsView>
#include <QRegularExpression>
#include <QTest>

#include <gtest/gtest.h>

#include "chart_gui_test_util.h"

using namespace ks::editor;

namespace {

using ks::editor::test::app;
using ks::editor::test::chartPath;

std::string str(const QRectF &r)
{
    return QStringLiteral("(%1,%2 %3x%4)").arg(r.x()).arg(r.y()).arg(r.width()).arg(r.height()).toStdString();
}

/**
 * Every overlap a reader would notice, as drawn by the scene: a label over a state or a pseudo-state,
 * over a superstate's title band or across its border, over a priority badge, two labels over each other, two sibling
 * states over each other, a child outside its superstate, a title that does not fit its state.
 */
QStringList overlaps(const ChartScene &scene)
{
    const Chart &c = scene.document()->chart();
    const Layout &l = scene.document()->layout();
    QStringList found;
    auto name = [&](const QString &id) {
        const Node *n = c.node(id);
        return n ? n->name + QStringLiteral(" (") + id + QLatin1Char(')') : id;
    };
    QMap<QString, QRectF> labels;
    for (const auto &t : c.transitions) {
        const QRectF r = scene.labelRectOf(t.id);
        if (!r.isEmpty())
            labels.insert(t.id, r);
    }
    for (auto it = labels.begin(); it != labels.end(); ++it) {
        for (const auto &n : c.nodes) {
            const QRectF nr = nodeRect(l, n);
            const bool composite = c.isComposite(n.id);
            const QRectF title(nr.left(), nr.top(), nr.width(), kTitleHeight);
            if (!composite && nr.intersects(*it))
                found << QStringLiteral("label of %1 %2 is over state %3").arg(it.key(), QString::fromStdString(str(*it)), name(n.id));
            if (composite && title.intersects(*it))
                found << QStringLiteral("label of %1 is over the title of %2").arg(it.key(), name(n.id));
            if (composite && nr.intersects(*it) && !nr.contains(*it))
                found << QStringLiteral("label of %1 crosses the border of %2").arg(it.key(), name(n.id));
        }
        for (const auto &t : c.transitions) {
            const QRectF badge = scene.priorityRectOf(t.id);
            if (!badge.isEmpty() && badge.intersects(*it))
                found << QStringLiteral("label of %1 is over the priority badge of %2").arg(it.key(), t.id);
        }
        for (auto jt = std::next(it); jt != labels.end(); ++jt)
            if (it->intersects(*jt))
                found << QStringLiteral("labels of %1 and %2 overlap").arg(it.key(), jt.key());
    }
    for (const auto &n : c.nodes) {
        const QRectF nr = nodeRect(l, n);
        if (!n.parent.isEmpty() && !nodeRect(l, *c.node(n.parent)).adjusted(0, kTitleHeight - 4, 0, 0).contains(nr))
            found << QStringLiteral("%1 is not inside its superstate below the title").arg(name(n.id));
        for (const auto &m : c.nodes)
            if (m.id > n.id && m.parent == n.parent && nodeRect(l, m).intersects(nr))
                found << QStringLiteral("states %1 and %2 overlap").arg(name(n.id), name(m.id));
        if (n.kind == NodeKind::State && QFontMetricsF(chartTitleFont()).horizontalAdvance(n.name) > nr.width() - 16)
            found << QStringLiteral("the title of %1 does not fit").arg(name(n.id));
    }
    return found;
}

class ChartLayoutTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        app();
        editor = std::make_unique<ChartEditor>();
        editor->resize(1200, 640);
        editor->show();
        ASSERT_TRUE(QTest::qWaitForWindowExposed(editor.get()));
    }
    std::unique_ptr<ChartEditor> editor;
};

} // namespace

TEST_F(ChartLayoutTest, TheAutoLayoutOfTheBundledChartsHasNoLabelOverAStateATitleOrAnotherLabel)
{
    for (const char *file : {"template.scxml", "pause_resume.scxml"}) {
        SCOPED_TRACE(file);
        ASSERT_TRUE(editor->load(chartPath(file)));
        QStringList before = overlaps(*editor->scene());
        ASSERT_TRUE(editor->autoLayout()) << "dot failed: " << editor->diagnostics().value(0).format().toStdString();
        const QStringList after = overlaps(*editor->scene());
        if (const QByteArray dir = qgetenv("KS_CHART_LAYOUT_OUT_DIR"); !dir.isEmpty()) {   // to look at it
            editor->exportImage(QString::fromLocal8Bit(dir) + QStringLiteral("/auto_%1.png").arg(QLatin1String(file)));
            QFile out(QString::fromLocal8Bit(dir) + QLatin1Char('/') + QLatin1String(file));
            if (out.open(QIODevice::WriteOnly))
                out.write(serializeChart(editor->document()->chart(), editor->document()->layout()));
        }
        EXPECT_TRUE(after.isEmpty()) << after.join('\n').toStdString();
        int labelled = 0;
        for (const auto &t : editor->document()->chart().transitions)
            labelled += !editor->scene()->labelRectOf(t.id).isEmpty();
        EXPECT_GE(labelled, 5) << "the check must see the labels";
        const QRectF b = editor->scene()->chartBounds();
        std::printf("[ figures  ] %s: auto layout %.0f x %.0f scene units, %lld labels; hand layout had %lld "
                    "overlaps at the 10 pt fonts\n",
                    file, b.width(), b.height(), static_cast<long long>(labelled), static_cast<long long>(before.size()));
        // Undo gives the hand layout back in one step.
        editor->document()->undoStack()->undo();
        EXPECT_EQ(editor->document()->layout(), loadChartFile(chartPath(file)).layout);
    }
}

TEST_F(ChartLayoutTest, AChartWithPositionsKeepsThemAChartWithoutIsLaidOutAutomatically)
{
    ASSERT_TRUE(editor->load(chartPath("template.scxml")));
    const ChartLoadResult file = loadChartFile(chartPath("template.scxml"));
    EXPECT_EQ(editor->document()->layout(), file.layout) << "opening a chart must keep the student's layout";
    EXPECT_FALSE(editor->document()->isModified());

    // The same chart without <ks:layout> (as another tool writes it, or an import): laid out by dot.
    QFile f(chartPath("template.scxml"));
    ASSERT_TRUE(f.open(QIODevice::ReadOnly));
    QString xml = QString::fromUtf8(f.readAll());
    xml.remove(QRegularExpression(QStringLiteral("<ks:layout>.*</ks:layout>"), QRegularExpression::DotMatchesEverythingOption));
    ASSERT_FALSE(xml.contains(QStringLiteral("ks:layout")));
    ASSERT_TRUE(editor->loadBytes(xml.toUtf8(), QString()));
    const Layout &l = editor->document()->layout();
    EXPECT_EQ(l.nodes.size(), editor->document()->chart().nodes.size());
    EXPECT_NE(l, tidyLayout(editor->document()->chart())) << "not the old tidy layout";
    const QStringList found = overlaps(*editor->scene());
    EXPECT_TRUE(found.isEmpty()) << found.join('\n').toStdString();
}

TEST_F(ChartLayoutTest, ALongGuardIsWrappedAndElidedAndTheFullTextIsTheTooltip)
{
    ASSERT_TRUE(editor->load(chartPath("template.scxml")));
    ChartDocument *doc = editor->document();
    const QString drive = doc->chart().nodeByName(QStringLiteral("DRIVE"));
    QString id;
    for (const auto &t : doc->chart().transitions)
        if (t.source == drive)
            id = t.id;
    ASSERT_FALSE(id.isEmpty());
    const QString guard = QStringLiteral(
        "abs(netDistance - distanceAtManeuverStart) >= SIDE_LENGTH_MM && !sensors.bumps_wheelDrops.bumpLeft && "
        "!sensors.bumps_wheelDrops.bumpRight && !sensors.bumps_wheelDrops.bumpCenter && accelAxes.x < 400");
    ASSERT_TRUE(doc->setField(id, ChartField::Guard, guard));
    const QString label = editor->scene()->labelTextOf(id);
    const QStringList lines = label.split('\n');
    EXPECT_LE(lines.size(), 4) << "three lines of guard, one of action" << label.toStdString();
    EXPECT_TRUE(label.contains(QChar(0x2026))) << "a guard that does not fit must end with an ellipsis: " << label.toStdString();
    const QFontMetricsF fm(chartLabelFont());
    for (const QString &line : lines)
        EXPECT_LE(fm.horizontalAdvance(line), kLabelWrapWidth + 0.5) << line.toStdString();
    const QString tip = editor->scene()->toolTipOf(id);
    EXPECT_TRUE(tip.contains(guard)) << "the tooltip must carry the whole guard: " << tip.toStdString();
    EXPECT_TRUE(tip.contains(QStringLiteral("distanceAtManeuverStart = netDistance;"))) << "and the action";
    // The tooltip is what the view shows on hover: the item under the label carries it.
    QGraphicsItem *under = editor->scene()->itemAt(editor->scene()->labelRectOf(id).center(), QTransform());
    ASSERT_NE(under, nullptr);
    EXPECT_EQ(under->toolTip(), tip);
    // A state's entry/during/exit are elided in the box, whole in its tooltip.
    EXPECT_TRUE(editor->scene()->toolTipOf(drive).contains(QStringLiteral("rightWheelSpeed = 100;")));
}

TEST_F(ChartLayoutTest, TheChartOpensFittedNeverAboveItsFontSizeAndStaysFittedWhenTheViewResizes)
{
    ASSERT_TRUE(editor->load(chartPath("pause_resume.scxml")));
    editor->autoLayout();
    auto fits = [&] {
        const QRect shown = editor->view()->mapFromScene(editor->scene()->chartBounds()).boundingRect();
        return editor->view()->viewport()->rect().adjusted(-2, -2, 2, 2).contains(shown);
    };
    EXPECT_TRUE(QTest::qWaitFor([&] { return fits(); }, 5000)) << "the chart is not fitted";
    EXPECT_LE(editor->zoom(), 1.0 + 1e-9);
    editor->resize(700, 500);
    QTest::qWait(50);
    EXPECT_TRUE(QTest::qWaitFor([&] { return fits(); }, 5000)) << "not refitted after a resize";
    const double small = editor->zoom();
    editor->resize(1800, 1000);
    EXPECT_TRUE(QTest::qWaitFor([&] { return editor->zoom() > small; }, 5000)) << "not refitted after a resize";
    EXPECT_LE(editor->zoom(), 1.0 + 1e-9) << "fitting must not blow the fonts up";
    // Once the student zooms, a resize keeps the zoom.
    editor->zoomBy(1.25);
    const double zoomed = editor->zoom();
    editor->resize(900, 600);
    QTest::qWait(100);
    EXPECT_DOUBLE_EQ(editor->zoom(), zoomed);
}

TEST_F(ChartLayoutTest, ANarrowEditorGivesTheDiagramTheWidthUntilTheStudentShowsThePanels)
{
    ASSERT_TRUE(editor->load(chartPath("template.scxml")));
    EXPECT_FALSE(editor->isCompact()) << "1200 px wide: palette, properties and C beside the diagram";
    editor->resize(ChartEditor::kPanelsFromWidth - 300, 500);
    ASSERT_TRUE(QTest::qWaitFor([&] { return editor->isCompact(); }, 5000)) << "narrow: the diagram alone";
    QAction *panels = nullptr;
    for (QAction *a : editor->findChildren<QAction *>())
        if (a->text() == QStringLiteral("Panels"))
            panels = a;
    ASSERT_NE(panels, nullptr);
    panels->trigger();   // the student's choice wins over the width
    EXPECT_FALSE(editor->isCompact());
    editor->resize(ChartEditor::kPanelsFromWidth - 200, 520);
    QTest::qWait(100);
    EXPECT_FALSE(editor->isCompact()) << "a resize undid the student's choice";
}
