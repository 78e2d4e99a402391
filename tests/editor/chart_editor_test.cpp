// chart_editor_test.cpp - offscreen widget tests: create, connect, rename, undo, code <-> diagram, export.
#include "chart_editor.h"
#include "chart_scene.h"

#include "ks/editor/chart_layout.h"

#include <QAction>
#include <QApplication>
#include <QFile>
#include <QGraphicsView>
#include <QLineEdit>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <gtest/gtest.h>

#include "chart_gui_test_util.h"

using namespace ks::editor;

namespace {

using ks::editor::test::app;
using ks::editor::test::chartPath;

class ChartEditorTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        app();
        editor = std::make_unique<ChartEditor>();
        editor->resize(1400, 800);
        editor->show();
        ASSERT_TRUE(QTest::qWaitForWindowExposed(editor.get()));
        editor->view()->setTransform(QTransform()); // 1:1 so scene and viewport agree on distances
    }
    QWidget *viewport() const { return editor->view()->viewport(); }
    QPoint at(const QPointF &scene) const { return editor->view()->mapFromScene(scene); }
    QPoint centreOf(const QString &id) const { return at(editor->document()->layout().nodes.value(id).center()); }
    void drag(const QPoint &from, const QPoint &to, Qt::KeyboardModifiers mods = {})
    {
        QTest::mousePress(viewport(), Qt::LeftButton, mods, from);
        QTest::mouseMove(viewport(), (from + to) / 2);
        QTest::mouseMove(viewport(), to);
        QTest::mouseRelease(viewport(), Qt::LeftButton, mods, to);
    }
    void useTool(const QString &text)
    {
        for (QAction *a : editor->findChildren<QAction *>())
            if (a->text() == text && a->isCheckable()) {
                a->trigger();
                return;
            }
        FAIL() << "no tool called " << text.toStdString();
    }
    QString stateNamed(const QString &name) const { return editor->document()->chart().nodeByName(name); }
    std::unique_ptr<ChartEditor> editor;
};

} // namespace

TEST_F(ChartEditorTest, DrawingARectangleWithTheStateToolCreatesAStateAndOffersARename)
{
    const int before = int(editor->document()->chart().nodes.size());
    useTool(QStringLiteral("State"));
    drag(at({500, 300}), at({700, 380}));
    ASSERT_EQ(editor->document()->chart().nodes.size(), before + 1) << "the drag should add one state";
    const QString id = editor->selectedIds().value(0);
    ASSERT_FALSE(id.isEmpty()) << "the new state should be selected";
    const QRectF r = editor->document()->layout().nodes.value(id);
    EXPECT_NEAR(r.width(), 200, kGridSize) << "the state should be as wide as the rectangle drawn";
    EXPECT_EQ(std::fmod(r.x(), kGridSize), 0.0) << "the state should snap to the grid";
    EXPECT_TRUE(editor->renameEditor()->isVisible()) << "a new state should open the inline rename";
    QTest::keyClicks(editor->renameEditor(), QStringLiteral("DRIVE"));
    QTest::keyClick(editor->renameEditor(), Qt::Key_Return);
    EXPECT_EQ(editor->document()->chart().node(id)->name, QStringLiteral("DRIVE"));
}

TEST_F(ChartEditorTest, DraggingFromOneStateToAnotherWithTheConnectToolAddsATransition)
{
    ChartDocument *doc = editor->document();
    const QString a = stateNamed(QStringLiteral("PAUSE_WAIT_PRESS"));
    const QString b = doc->addState(QStringLiteral("DRIVE"), QString(), {500, 40, 160, 60});
    useTool(QStringLiteral("Connect"));
    drag(centreOf(a), centreOf(b));
    ASSERT_EQ(doc->chart().outgoing(a).size(), 1) << "one transition should leave PAUSE_WAIT_PRESS";
    const auto *t = doc->chart().outgoing(a).first();
    EXPECT_EQ(t->target, b);
    EXPECT_EQ(editor->selectedIds(), QStringList{t->id}) << "the new transition should be selected";
    EXPECT_EQ(editor->scene()->elementAt(editor->scene()->anchorOf(t->id)), t->id)
        << "the transition should be drawn where its label is";
    doc->undoStack()->undo();
    EXPECT_TRUE(doc->chart().outgoing(a).isEmpty()) << "undo should remove the transition";
}

TEST_F(ChartEditorTest, AltDragConnectsInTheSelectTool)
{
    ChartDocument *doc = editor->document();
    const QString a = stateNamed(QStringLiteral("PAUSE_WAIT_PRESS"));
    const QString b = doc->addState(QStringLiteral("DRIVE"), QString(), {500, 200, 160, 60});
    drag(centreOf(a), centreOf(b), Qt::AltModifier);
    EXPECT_EQ(doc->chart().outgoing(a).size(), 1);
}

TEST_F(ChartEditorTest, DoubleClickRenamesInlineAndBadNamesAreRefusedWithAFinding)
{
    ChartDocument *doc = editor->document();
    const QString a = stateNamed(QStringLiteral("PAUSE_WAIT_PRESS"));
    QTest::mouseDClick(viewport(), Qt::LeftButton, {}, centreOf(a));
    ASSERT_TRUE(editor->renameEditor()->isVisible()) << "double-click should open the rename field";
    EXPECT_EQ(editor->renameEditor()->text(), QStringLiteral("PAUSE_WAIT_PRESS"));
    editor->renameEditor()->selectAll();
    QTest::keyClicks(editor->renameEditor(), QStringLiteral("3 bad"));
    QTest::keyClick(editor->renameEditor(), Qt::Key_Return);
    EXPECT_EQ(doc->chart().node(a)->name, QStringLiteral("PAUSE_WAIT_PRESS")) << "a bad name must not be taken";
    bool reported = false;
    for (const auto &d : editor->diagnostics())
        reported = reported || (d.element == a && d.message.contains(QStringLiteral("C identifier")));
    EXPECT_TRUE(reported) << "the refusal should be listed under the diagram";

    QTest::mouseDClick(viewport(), Qt::LeftButton, {}, centreOf(a));
    editor->renameEditor()->selectAll();
    QTest::keyClicks(editor->renameEditor(), QStringLiteral("PAUSE_IDLE"));
    QTest::keyClick(editor->renameEditor(), Qt::Key_Return);
    EXPECT_EQ(doc->chart().node(a)->name, QStringLiteral("PAUSE_IDLE"));
    EXPECT_TRUE(editor->generatedCode().text.contains(QStringLiteral("PAUSE_IDLE = 0")))
        << "the generated C should follow the rename";
}

TEST_F(ChartEditorTest, UndoActionRevertsEachStepAndMovesMergePerDrag)
{
    ChartDocument *doc = editor->document();
    const QString a = stateNamed(QStringLiteral("PAUSE_WAIT_PRESS"));
    const QString code = editor->generatedCode().text;
    const QPointF start = doc->layout().nodes.value(a).topLeft();
    const int steps = doc->undoStack()->count();
    QTest::mousePress(viewport(), Qt::LeftButton, {}, centreOf(a));
    for (int i = 1; i <= 8; ++i)
        QTest::mouseMove(viewport(), centreOf(a) + QPoint(10, 5));
    QTest::mouseRelease(viewport(), Qt::LeftButton, {}, centreOf(a));
    EXPECT_EQ(doc->undoStack()->count(), steps + 1) << "one drag should be one undo step";
    EXPECT_NE(doc->layout().nodes.value(a).topLeft(), start) << "the drag should move the state";
    EXPECT_EQ(editor->generatedCode().text, code) << "moving a state must not change the C";
    QAction *undo = nullptr;
    for (QAction *x : editor->findChildren<QAction *>())
        if (x->text().startsWith(QStringLiteral("Undo")))
            undo = x;
    ASSERT_NE(undo, nullptr) << "the toolbar should have an Undo action";
    undo->trigger();
    EXPECT_EQ(doc->layout().nodes.value(a).topLeft(), start) << "undo should put the state back";
}

TEST_F(ChartEditorTest, SelectingATransitionSelectsItsGeneratedLinesAndBack)
{
    QString err;
    ASSERT_TRUE(editor->load(chartPath("template.scxml"), &err)) << err.toStdString();
    const ChartDocument *doc = editor->document();
    const QString drive = doc->chart().nodeByName(QStringLiteral("DRIVE"));
    const QString t = doc->chart().outgoing(drive).first()->id;
    QSignalSpy spy(editor.get(), &ChartEditor::generatedLinesSelected);
    editor->selectElement(t);
    ASSERT_GE(spy.count(), 1);
    const auto lines = spy.last().first().value<QVector<int>>();
    EXPECT_EQ(lines, editor->generatedCode().linesOfElement(t));
    ASSERT_FALSE(lines.isEmpty());
    editor->selectElement(QString());
    editor->selectElementAtGeneratedLine(lines.first());
    EXPECT_EQ(editor->selectedIds(), QStringList{t}) << "a click on the C line should select the transition";
}

TEST_F(ChartEditorTest, ValidationMarksAndCompilerErrorsReachTheFindingsList)
{
    ChartDocument *doc = editor->document();
    const QString a = stateNamed(QStringLiteral("PAUSE_WAIT_PRESS"));
    const QString b = doc->addState(QStringLiteral("LOST"), QString(), {500, 40, 160, 60});
    bool unreachable = false;
    for (const auto &d : editor->diagnostics())
        unreachable = unreachable || (d.element == b && d.code == QLatin1String("unreachable"));
    EXPECT_TRUE(unreachable) << "a state nobody enters should be marked";
    const QString t = doc->addTransition(a, b);
    doc->setField(t, ChartField::Guard, QStringLiteral("sensors.nothing"));
    editor->checkCompiles();
    bool compile = false;
    for (const auto &d : editor->diagnostics())
        compile = compile || (d.element == t && d.field == QLatin1String("guard") && d.code == QLatin1String("compile"));
    EXPECT_TRUE(compile) << "the compiler error should be put on the guard";
}

TEST_F(ChartEditorTest, CopyPasteAndDeleteWorkOnTheSelection)
{
    ChartDocument *doc = editor->document();
    const QString a = stateNamed(QStringLiteral("PAUSE_WAIT_PRESS"));
    editor->selectElement(a);
    editor->copySelection();
    editor->paste();
    EXPECT_FALSE(stateNamed(QStringLiteral("PAUSE_WAIT_PRESS_2")).isEmpty()) << "the pasted copy gets a new name";
    editor->deleteSelection();
    EXPECT_TRUE(stateNamed(QStringLiteral("PAUSE_WAIT_PRESS_2")).isEmpty()) << "delete removes the pasted copy";
    doc->undoStack()->undo();
    EXPECT_FALSE(stateNamed(QStringLiteral("PAUSE_WAIT_PRESS_2")).isEmpty());
}

TEST_F(ChartEditorTest, ExportsPngAndSvg)
{
    QString err;
    ASSERT_TRUE(editor->load(chartPath("pause_resume.scxml"), &err)) << err.toStdString();
    QTemporaryDir dir;
    const QString png = dir.filePath(QStringLiteral("c.png")), svg = dir.filePath(QStringLiteral("c.svg"));
    ASSERT_TRUE(editor->exportImage(png, &err)) << err.toStdString();
    ASSERT_TRUE(editor->exportImage(svg, &err)) << err.toStdString();
    QImage img(png);
    EXPECT_GT(img.width(), 400) << "the PNG should show the whole chart";
    QFile f(svg);
    ASSERT_TRUE(f.open(QIODevice::ReadOnly));
    EXPECT_TRUE(f.readAll().contains("TURN_AWAY")) << "the SVG should contain the state names as text";
    EXPECT_FALSE(editor->exportImage(dir.filePath(QStringLiteral("c.bmp")), &err));
    EXPECT_TRUE(exportChartFile(chartPath("template.scxml"), dir.filePath(QStringLiteral("t.svg")), &err))
        << err.toStdString();
    const QByteArray shot = qgetenv("KS_CHART_SCREENSHOT");
    if (!shot.isEmpty()) { // docs/statecharts.md's screenshot: KS_CHART_SCREENSHOT=path
        ASSERT_TRUE(editor->load(chartPath("template.scxml"), &err));
        editor->setActiveState(editor->document()->chart().nodeByName(QStringLiteral("DRIVE")));
        editor->selectElement(editor->document()->chart().outgoing(
            editor->document()->chart().nodeByName(QStringLiteral("DRIVE"))).first()->id);
        editor->grab().save(QString::fromLocal8Bit(shot));
    }
}

TEST_F(ChartEditorTest, DraggingATransitionLabelMovesOnlyTheLabel)
{
    ChartDocument *doc = editor->document();
    const QString a = stateNamed(QStringLiteral("PAUSE_WAIT_PRESS"));
    const QString b = doc->addState(QStringLiteral("DRIVE"), QString(), {600, 40, 160, 60});
    const QString t = doc->addTransition(a, b);
    doc->setField(t, ChartField::Guard, QStringLiteral("sensors.buttons.B0"));
    const QString code = editor->generatedCode().text;
    const QPoint label = at(editor->scene()->anchorOf(t));
    ASSERT_EQ(editor->scene()->elementAt(editor->scene()->anchorOf(t)), t);
    drag(label, label + QPoint(0, 40));
    EXPECT_NEAR(doc->layout().labels.value(t).y(), 40, 1) << "the label should follow the drag";
    EXPECT_EQ(editor->generatedCode().text, code) << "moving a label must not change the C";
}
