// test_editor.cpp - the code editor: course API completion, compiler markers, diagnostics jump, find/replace.
#include "gui_test_support.h"

#include "code/code_editor.h"
#include "code/course_api.h"
#include "code/find_bar.h"
#include "gui/diagnostics_panel.h"
#include "gui/sensor_panel.h"

#include <Qsci/qscilexer.h>

#include <gtest/gtest.h>

#include <QApplication>
#include <QImage>
#include <QRegularExpression>

using namespace ks::editor;
using ks::app::test::readText;

TEST(CodeEditor, CompletionOffersEveryFieldOfTheCourseSensorStruct)
{
    // Every field declared in the course header must be completable, under the path students write.
    const QString header = readText(QStringLiteral(KS_TEST_SOURCE_DIR "/nav/include/KobukiSensorType.h"));
    ASSERT_FALSE(header.isEmpty()) << "cannot read the course header";
    const QStringList entries = courseApiEntries();
    const QStringList expected = {
        "sensors.bumps_wheelDrops.bumpLeft", "sensors.bumps_wheelDrops.wheeldropRight",
        "sensors.cliffCenter",           "sensors.cliffRightSignal",
        "sensors.buttons.B0",            "sensors.LeftWheelEncoder",
        "sensors.AngleRate",             "accelAxes.z",
        "netAngle",                      "pLeftWheelSpeed"};
    for (const QString &e : expected)
        EXPECT_TRUE(entries.contains(e)) << "autocompletion lacks " << e.toStdString();
    // Each completion's last component must exist in the header (no invented names).
    for (const QString &e : entries) {
        if (!e.startsWith("sensors."))
            continue;
        const QString field = e.section('.', -1);
        EXPECT_TRUE(header.contains(QRegularExpression("\\b" + field + "\\b")))
            << "completion " << e.toStdString() << " names a field the course header does not declare";
    }
}

TEST(CodeEditor, CompilerMarkersCarryTheirMessageForTheHover)
{
    ks::app::test::ensureApp();
    CodeEditor editor;
    editor.setText("int a;\nint b = ;\nint c;\n");
    editor.setMarkers({{2, 9, true, "expected expression before ';' token"}, {3, 5, false, "unused variable 'c'"}});
    EXPECT_EQ(editor.markerMessage(2), QString("error: expected expression before ';' token"));
    EXPECT_EQ(editor.markerMessage(3), QString("warning: unused variable 'c'"));
    EXPECT_TRUE(editor.markerMessage(1).isEmpty()) << "line 1 has no diagnostic but shows a message";
    EXPECT_NE(editor.markersAtLine(1), 0u) << "no error marker in the margin of line 2";
    editor.setMarkers({});
    EXPECT_TRUE(editor.markerMessage(2).isEmpty()) << "clearing the markers left a message behind";
    EXPECT_EQ(editor.markersAtLine(1), 0u) << "clearing the markers left a margin marker";
}

namespace {
/** The editor as painted: the marker-margin cell and a text-area pixel of a 1-based line. */
struct Painted {
    QImage image;
    int marginLeft = 0, marginWidth = 0, lineHeight = 0;
    std::vector<int> lineTop;   // y of each line's top
    explicit Painted(CodeEditor &editor)
    {
        image = editor.viewport()->grab().toImage();
        marginLeft = editor.marginWidth(0);
        marginWidth = editor.marginWidth(1);
        lineHeight = int(editor.SendScintilla(QsciScintilla::SCI_TEXTHEIGHT, 0));
        for (int l = 0; l < editor.lines(); ++l)
            lineTop.push_back(int(editor.SendScintilla(QsciScintilla::SCI_POINTYFROMPOSITION, 0,
                                                       editor.positionFromLineIndex(l, 0))));
    }
    QRect cell(int line) const { return QRect(marginLeft, lineTop[size_t(line - 1)], marginWidth, lineHeight); }
    /** The lightest pixel in a 3x3 patch at the cell's centre (a cross is white there, a dot is not). */
    int centreLightness(int line) const
    {
        const QPoint c = cell(line).center();
        int best = 0;
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                best = std::max(best, QColor(image.pixel(c + QPoint(dx, dy))).lightness());
        return best;
    }
    int redPixels(int line) const
    {
        int n = 0;
        const QRect r = cell(line);
        for (int y = r.top(); y <= r.bottom(); ++y)
            for (int x = r.left(); x <= r.right(); ++x) {
                const QColor c(image.pixel(x, y));
                n += c.red() > 150 && c.green() < 90 && c.blue() < 90;
            }
        return n;
    }
    QColor textBackground(int line) const { return QColor(image.pixel(image.width() - 30, lineTop[size_t(line - 1)] + lineHeight / 2)); }
};
} // namespace

// #17: the red dot of a compile error looked like a breakpoint (every IDE draws breakpoints so).
TEST(CodeEditor, ACompileErrorDoesNotLookLikeABreakpoint)
{
    ks::app::test::ensureApp();
    CodeEditor editor;
    editor.resize(500, 220);
    editor.setText("int a;\nint b = ;\nint c;\nint d;\nint e;\n");
    editor.setCursorPosition(4, 0);
    editor.setMarkers({{2, 9, true, "expected expression before ';' token"}});
    editor.toggleBreakpoint(4);
    editor.show();
    QApplication::processEvents();
    const long errorSymbol = editor.SendScintilla(QsciScintilla::SCI_MARKERSYMBOLDEFINED, editor.errorMarkerNumber());
    EXPECT_NE(errorSymbol, long(QsciScintilla::SC_MARK_CIRCLE)) << "a compile error is drawn as a dot";
    EXPECT_NE(errorSymbol, editor.SendScintilla(QsciScintilla::SCI_MARKERSYMBOLDEFINED, editor.breakpointMarkerNumber()));
    const Painted p(editor);
    EXPECT_GT(p.redPixels(2), 20) << "the error symbol is red";
    EXPECT_GT(p.centreLightness(2), 200) << "the error symbol has a white cross at its centre (not a filled dot)";
    EXPECT_LT(p.centreLightness(4), 200) << "control: the breakpoint arrow is solid at its centre";
    // The whole error line is tinted, the line below is not.
    const QColor tinted = p.textBackground(2), plain = p.textBackground(3);
    EXPECT_GT(tinted.red() - tinted.green(), 15) << "the error line has no red tint";
    EXPECT_LT(std::abs(plain.red() - plain.green()), 10);
}

TEST(CodeEditor, EditingAMarkedLineRemovesItsMarkerAndTheOthersFollowTheirLines)
{
    ks::app::test::ensureApp();
    CodeEditor editor;
    editor.setText("int a;\nint b = ;\nint c;\nint d\nint e;\n");
    editor.setMarkers({{2, 9, true, "expected expression before ';' token"}, {4, 6, true, "expected ';'"}});
    const unsigned errorBit = 1u << editor.errorMarkerNumber();
    // A line added above: both messages move down with their lines.
    editor.insertAt("// header\n", 0, 0);
    EXPECT_TRUE(editor.markerMessage(2).isEmpty()) << "the message stayed on the old line number";
    EXPECT_EQ(editor.markerMessage(3), QString("error: expected expression before ';' token"));
    EXPECT_EQ(editor.markerMessage(5), QString("error: expected ';'"));
    // The student fixes line 3 (was 2): its marker goes at once, line 5's stays.
    editor.insertAt("1", 2, 8);
    EXPECT_EQ(editor.text(2), QString("int b = 1;\n"));
    EXPECT_TRUE(editor.markerMessage(3).isEmpty()) << "the fixed line still shows its error";
    EXPECT_EQ(editor.markersAtLine(2) & errorBit, 0u) << "the fixed line keeps its margin marker";
    EXPECT_EQ(editor.markers().size(), 1);
    EXPECT_NE(editor.markersAtLine(4) & errorBit, 0u);
    EXPECT_EQ(editor.markerMessage(5), QString("error: expected ';'"));
}

TEST(CodeEditor, ActivatingADiagnosticJumpsToItsLine)
{
    ks::app::test::ensureApp();
    CodeEditor editor;
    QString text;
    for (int i = 1; i <= 60; ++i)
        text += QStringLiteral("int line%1;\n").arg(i);
    editor.setText(text);
    ks::app::DiagnosticsPanel panel;
    QObject::connect(&panel, &ks::app::DiagnosticsPanel::activated, &editor,
                     [&](const QString &, int line, int column) { editor.goToLine(line, column); });
    ks::sim::Diagnostic d;
    d.file = "kobukiNavigationStatechart.c";
    d.line = 42;
    d.column = 5;
    d.message = "'foo' undeclared";
    panel.setDiagnostics({d});
    ASSERT_EQ(panel.topLevelItemCount(), 1);
    EXPECT_TRUE(panel.topLevelItem(0)->text(1).contains(":42:5")) << "the list does not show line:column";
    panel.activateRow(0);
    EXPECT_EQ(editor.currentLine(), 42) << "activating the diagnostic did not move the cursor to its line";
}

TEST(CodeEditor, FindAndReplaceAllChangesEveryMatchInOneUndoStep)
{
    ks::app::test::ensureApp();
    QsciScintilla editor;
    editor.setText("DRIVE; TURN; DRIVE; drive;\n");
    FindBar bar;
    bar.setEditor(&editor);
    bar.setFindText("DRIVE");
    bar.setReplaceText("FORWARD");
    EXPECT_TRUE(bar.findNext()) << "find did not find DRIVE";
    EXPECT_EQ(bar.replaceAll(), 3) << "replace-all is case-insensitive by default and should hit 3 matches";
    EXPECT_EQ(editor.text(), QString("FORWARD; TURN; FORWARD; FORWARD;\n"));
    editor.undo();
    EXPECT_EQ(editor.text(), QString("DRIVE; TURN; DRIVE; drive;\n")) << "one undo should revert replace-all";
}

TEST(SensorPanel, ShowsEveryFieldOfARow)
{
    ks::app::test::ensureApp();
    ks::app::SensorPanel panel;
    panel.setStateNames({"INITIAL", "PAUSE", "UNPAUSE_PRESS", "UNPAUSE_RELEASE", "DRIVE", "TURN"});
    ks::sim::TraceRow row;
    row.sensors.bumps_wheelDrops.bumpLeft = true;
    row.sensors.cliffRightSignal = 742;
    row.sensors.buttons.B0 = true;
    row.netAngle = -90;
    row.leftCmd_mm_s = 100;
    row.accel = {0.01, -0.02, 0.99};
    row.state = 4;
    panel.setRow(row);
    EXPECT_EQ(panel.value("sensors.bumps_wheelDrops.bumpLeft"), QString("true"));
    EXPECT_EQ(panel.value("sensors.bumps_wheelDrops.bumpRight"), QString("false"));
    EXPECT_EQ(panel.value("sensors.cliffRightSignal"), QString("742"));
    EXPECT_EQ(panel.value("sensors.buttons.B0"), QString("true"));
    EXPECT_TRUE(panel.value("netAngle").startsWith("-90")) << panel.value("netAngle").toStdString();
    EXPECT_TRUE(panel.value("*pLeftWheelSpeed").startsWith("100"));
    EXPECT_EQ(panel.value("accelAxes.z"), QString("0.990"));
    EXPECT_EQ(panel.value("state"), QString("DRIVE (4)")) << "the state is not named from the enum";
    for (const char *field : {"sensors.LeftWheelEncoder", "sensors.RightWheelOverCurrent", "sensors.TimeStamp",
                              "sensors.BatteryVoltage", "sensors.chargingState", "sensors.Angle",
                              "sensors.AngleRate", "sensors.cliffLeft", "sensors.LeftWheelPWM"})
        EXPECT_FALSE(panel.value(field).isEmpty()) << "the sensor panel does not show " << field;
}

TEST(CodeEditor, CompletionFollowsTheDottedPathTheStudentTypes)
{
    ks::app::test::ensureApp();
    CodeEditor editor;
    auto *apis = qobject_cast<CourseApis *>(editor.lexer()->apis());
    ASSERT_NE(apis, nullptr) << "the editor's lexer has no course API completion";
    QStringList list;
    apis->updateAutoCompletionList({"sensors", "bumps_wheelDrops", "bump"}, list);
    EXPECT_EQ(list, (QStringList{"bumpLeft", "bumpCenter", "bumpRight"}))
        << "after 'sensors.bumps_wheelDrops.bump' the bumper fields should be offered";
    list.clear();
    apis->updateAutoCompletionList({"sensors", "cliffL"}, list);
    EXPECT_EQ(list, (QStringList{"cliffLeft", "cliffLeftSignal"}));
    list.clear();
    apis->updateAutoCompletionList({"accelAxes", ""}, list);
    EXPECT_EQ(list, (QStringList{"x", "y", "z"}));
}
