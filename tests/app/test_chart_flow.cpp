// test_chart_flow.cpp - a student's path with a chart and no C: draw, save, quit, reopen, run, grade;
// Import C and Export diagram from the File menu.
#include "gui_test_support.h"

#include "chart_editor.h"
#include "gui/main_window.h"
#include "gui/run_controller.h"
#include "gui/sim_view.h"
#include "gui/workspace.h"
#include "ks/editor/chart_file.h"
#include "ks/editor/chart_layout.h"
#include "ks/sim/world.h"

#include <gtest/gtest.h>

#include <QDir>
#include <QFileInfo>
#include <QImage>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>

using namespace ks::app;
using ks::app::test::readText;
using ks::app::test::waitFor;
using ks::app::test::writeText;

namespace {

/**
 * Draws the template's square as a student would on an empty new chart (through the document the
 * editor's tools change): wait for Play, drive 250 mm, turn 90 degrees, drive again.
 */
void drawSquare(ks::editor::ChartDocument &doc)
{
    using ks::editor::ChartField;
    const QString wait = doc.chart().nodeByName(QStringLiteral("PAUSE_WAIT_PRESS"));
    ASSERT_FALSE(wait.isEmpty()) << "a new chart should start with PAUSE_WAIT_PRESS";
    const QString drive = doc.addState(QStringLiteral("DRIVE"), QString(), QRectF(420, 40, 220, 60));
    const QString turn = doc.addState(QStringLiteral("TURN"), QString(), QRectF(420, 220, 220, 60));
    ks::editor::Variable distance, angle;
    distance.name = QStringLiteral("distanceAtManeuverStart");
    angle.name = QStringLiteral("angleAtManeuverStart");
    distance.type = angle.type = QStringLiteral("int32_t");
    distance.initial = angle.initial = QStringLiteral("0");
    doc.setVariables({distance, angle});
    const QString play = doc.addTransition(wait, drive);
    ASSERT_TRUE(doc.setField(play, ChartField::Guard, QStringLiteral("sensors.buttons.B0")));
    ASSERT_TRUE(doc.setField(play, ChartField::Action, QStringLiteral("distanceAtManeuverStart = netDistance;")));
    ASSERT_TRUE(doc.setField(drive, ChartField::During, QStringLiteral("leftWheelSpeed = 100;\nrightWheelSpeed = 100;")));
    const QString toTurn = doc.addTransition(drive, turn);
    ASSERT_TRUE(doc.setField(toTurn, ChartField::Guard,
                             QStringLiteral("abs(netDistance - distanceAtManeuverStart) >= 250")));
    ASSERT_TRUE(doc.setField(toTurn, ChartField::Action, QStringLiteral("angleAtManeuverStart = netAngle;")));
    ASSERT_TRUE(doc.setField(turn, ChartField::During, QStringLiteral("leftWheelSpeed = 100;\nrightWheelSpeed = -100;")));
    const QString toDrive = doc.addTransition(turn, drive);
    ASSERT_TRUE(doc.setField(toDrive, ChartField::Guard, QStringLiteral("abs(netAngle - angleAtManeuverStart) >= 90")));
    ASSERT_TRUE(doc.setField(toDrive, ChartField::Action, QStringLiteral("distanceAtManeuverStart = netDistance;")));
}

QString resource(const QString &relative)
{
    return QDir(QString::fromStdString(ks::sim::resourcesDir())).filePath(relative);
}

} // namespace

TEST(ChartFlow, DrawSaveQuitReopenRunAndGradeAChartWithoutAWorkspaceOrC)
{
    QTemporaryDir dir;
    const QString path = dir.filePath("square.scxml");
    {
        auto w = ks::app::test::makeTestWindow();
        ASSERT_TRUE(w->newChart());
        drawSquare(*w->chartEditor()->document());
        ASSERT_FALSE(w->chartEditor()->document()->chart().transitions.isEmpty());
        EXPECT_TRUE(w->chartEditor()->generatedCode().ok) << "the drawn chart does not generate C";
        // Quit: the prompt says Save, the Save As dialog names the file.
        int prompts = 0;
        w->setSaveChooser([&](const QString &, const QString &) {
            ++prompts;
            return SaveChoice::Save;
        });
        w->setSaveFileChooser([&](const QString &, const QString &, const QString &) { return path; });
        EXPECT_TRUE(w->close()) << "quitting with Save did not close the window";
        EXPECT_EQ(prompts, 1) << "quitting with an unsaved chart must ask exactly once";
    }
    ASSERT_TRUE(QFileInfo::exists(path)) << "Save in the quit prompt wrote nothing";

    auto w = ks::app::test::makeTestWindow();
    ASSERT_TRUE(w->openDocument(path));
    ASSERT_FALSE(w->workspace()->isOpen()) << "the test must run without a workspace";
    EXPECT_FALSE(w->chartEditor()->document()->chart().nodeByName("TURN").isEmpty()) << "the reopened chart lost TURN";

    RunController *run = w->runController();
    w->setSpeed(5.0);
    w->buildAndRun();
    ASSERT_TRUE(waitFor([&] { return run->phase() == RunController::Phase::Running; }, 120000))
        << "Build & Run of the chart did not start";
    EXPECT_TRUE(QFileInfo::exists(dir.filePath("generated/kobukiNavigationStatechart.c")))
        << "the chart's C was not generated beside it";
    ASSERT_TRUE(waitFor([&] { return run->rows().size() > 20; }, 30000));
    const auto start = run->rows().front().pose;
    EXPECT_LT(std::hypot(run->rows().back().pose.x_m - start.x_m, run->rows().back().pose.y_m - start.y_m), 0.005)
        << "the chart drove before Play";
    ks::app::test::clickPlay(w->simView());
    // 250 mm, then the turn: the heading changes by more than 45 degrees.
    EXPECT_TRUE(waitFor([&] { return std::fabs(run->rows().back().pose.yaw_rad - start.yaw_rad) > 0.8; }, 60000))
        << "the drawn chart did not drive and turn after Play";
    w->resetRun();

    QSignalSpy graded(w.get(), &MainWindow::gradeFinished);
    w->startGrade();
    ASSERT_TRUE(waitFor([&] { return graded.count() == 1; }, 600000)) << "Grade of the chart did not finish";
    EXPECT_GT(graded.front().at(1).toDouble(), 0.0) << "the grade has no maximum score";
    std::printf("[ figures  ] drawn square chart graded %.1f / %.1f\n", graded.front().at(0).toDouble(),
                graded.front().at(1).toDouble());
}

TEST(ChartFlow, ImportCMakesAnUnsavedChartAndARefusedFileChangesNothing)
{
    QTemporaryDir dir;
    const QString c = dir.filePath("mine.c");
    writeText(c, readText(resource("controllers/template.c")));
    auto w = ks::app::test::makeTestWindow();
    ASSERT_TRUE(w->importC(c)) << "the course template could not be imported";
    const auto &chart = w->chartEditor()->document()->chart();
    EXPECT_FALSE(chart.nodeByName("DRIVE").isEmpty()) << "the imported chart lacks the template's DRIVE";
    EXPECT_TRUE(w->chartPath().isEmpty()) << "an imported chart must not have a file before it is saved";
    EXPECT_TRUE(w->chartModified()) << "an imported chart must count as unsaved";
    QString suggested;
    w->setSaveFileChooser([&](const QString &, const QString &s, const QString &) {
        suggested = s;
        return QString();   // cancel
    });
    EXPECT_FALSE(w->saveChart());
    EXPECT_EQ(suggested, dir.filePath("mine.scxml")) << "Save As should suggest the C file's name";

    const QString bad = dir.filePath("not_a_controller.c");
    writeText(bad, "int main(void) { return 0; }\n");
    QStringList warnings;
    w->setWarner([&](const QString &, const QString &m) { warnings << m; });
    EXPECT_FALSE(w->importC(bad));
    ASSERT_EQ(warnings.size(), 1) << "a refused import must say why";
    EXPECT_TRUE(warnings.front().contains("not_a_controller.c")) << warnings.front().toStdString();
    EXPECT_FALSE(w->chartEditor()->document()->chart().nodeByName("DRIVE").isEmpty())
        << "a refused import replaced the open chart";
    w->setSaveChooser([](const QString &, const QString &) { return SaveChoice::Discard; });
}

TEST(ChartFlow, ExportDiagramWritesAPngAndAnSvg)
{
    QTemporaryDir dir;
    auto w = ks::app::test::makeTestWindow();
    ASSERT_TRUE(w->openDocument(resource("charts/template.scxml")));
    ASSERT_TRUE(w->exportDiagram(dir.filePath("chart.png")));
    const QImage png(dir.filePath("chart.png"));
    EXPECT_GT(png.width(), 300) << "the PNG is empty or tiny";
    ASSERT_TRUE(w->exportDiagram(dir.filePath("chart.svg")));
    const QString svg = readText(dir.filePath("chart.svg"));
    EXPECT_TRUE(svg.contains("<svg")) << "not an SVG";
    EXPECT_TRUE(svg.contains("DRIVE")) << "the SVG lacks the state names";
}

TEST(ChartFlow, ImportCIsTheCliImportACourseStyleFileBecomesAChartARefusalNamesItsLine)
{
    // File > Import C is ks::codegen::importCFile, the same import as `codegen --import`.
    const QString corpus = QStringLiteral(KS_TEST_SOURCE_DIR "/tests/fixtures/controllers/import/");
    QTemporaryDir dir;
    const QString c = dir.filePath("course_style_square.c");
    writeText(c, readText(corpus + "course_style_square.c"));
    auto w = ks::app::test::makeTestWindow();
    QStringList warnings;
    w->setWarner([&](const QString &, const QString &m) { warnings << m; });
    ASSERT_TRUE(w->importC(c)) << warnings.join('\n').toStdString();
    const auto &chart = w->chartEditor()->document()->chart();
    EXPECT_EQ(chart.name, QStringLiteral("course_style_square")) << "the chart is named after the imported file";
    EXPECT_FALSE(chart.nodeByName("DRIVE").isEmpty());
    bool guardKept = false;   // `else if (state == DRIVE && abs(...) >= ...)`: the transition the old import dropped
    for (const auto &t : chart.transitions)
        guardKept = guardKept || (chart.node(t.source)->name == "DRIVE" && t.guard.contains("abs(netDistance"));
    EXPECT_TRUE(guardKept) << "the DRIVE -> TURN transition of the course style was not imported";
    EXPECT_TRUE(w->chartEditor()->generatedCode().ok) << "the imported chart does not generate C";
    // An imported chart has no positions of its own: it is laid out by Graphviz, not by the old tidy layout.
    const auto &layout = w->chartEditor()->document()->layout();
    EXPECT_EQ(layout.nodes.size(), chart.nodes.size());
    EXPECT_NE(layout, ks::editor::tidyLayout(chart)) << "the import was not auto laid out";

    const QString bad = dir.filePath("refuse_early_return.c");
    writeText(bad, readText(corpus + "refuse_early_return.c"));
    EXPECT_FALSE(w->importC(bad));
    ASSERT_EQ(warnings.size(), 1) << "a refused import must say why";
    EXPECT_TRUE(warnings.front().contains(bad + ":26:")) << "the refusal names file:line:\n" << warnings.front().toStdString();
    EXPECT_TRUE(warnings.front().contains("`return`")) << "and why:\n" << warnings.front().toStdString();
    EXPECT_EQ(w->chartEditor()->document()->chart().name, QStringLiteral("course_style_square"))
        << "a refused import replaced the open chart";
    w->setSaveChooser([](const QString &, const QString &) { return SaveChoice::Discard; });
}

TEST(ChartFlow, AHandWrittenFileInGeneratedIsNeverOverwritten)
{
    QTemporaryDir dir;
    const QString chartPath = dir.filePath("square.scxml");
    writeText(chartPath, readText(resource("charts/template.scxml")));
    const QString generated = dir.filePath("generated/kobukiNavigationStatechart.c");
    QDir().mkpath(dir.filePath("generated"));
    const QString mine = "/* my own controller, not generated */\nint x;\n";
    writeText(generated, mine);
    auto w = ks::app::test::makeTestWindow();
    ASSERT_TRUE(w->openDocument(chartPath));
    QStringList warnings;
    w->setWarner([&](const QString &, const QString &m) { warnings << m; });
    w->buildAndRun();
    ASSERT_TRUE(waitFor([&] { return !warnings.isEmpty(); }, 30000)) << "Build & Run did not warn";
    EXPECT_TRUE(warnings.front().contains("kobukiNavigationStatechart.c")) << warnings.front().toStdString();
    EXPECT_TRUE(warnings.front().contains("not generated by Kobuki Studio")) << warnings.front().toStdString();
    EXPECT_EQ(readText(generated), mine) << "the hand-written file in generated/ was overwritten";
    EXPECT_NE(w->runController()->phase(), RunController::Phase::Running) << "a run started without the chart's C";

    // Once the student moves it away, the chart's C is generated there (with the header).
    QFile::rename(generated, dir.filePath("mine.c"));
    warnings.clear();
    w->buildAndRun();
    ASSERT_TRUE(waitFor([&] { return QFileInfo::exists(generated); }, 60000)) << warnings.join('\n').toStdString();
    EXPECT_TRUE(readText(generated).contains("generated by Kobuki Studio"));
    EXPECT_EQ(readText(dir.filePath("mine.c")), mine);
    w->resetRun();
}
