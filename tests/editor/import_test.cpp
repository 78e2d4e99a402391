// import_test.cpp - importing template-shaped C: our template gives the bundled template chart.
#include "ks/codegen/codegen.h"
#include "ks/codegen/import_c.h"
#include "ks/editor/chart_file.h"
#include "ks/editor/chart_validation.h"

#include <QFile>

#include <gtest/gtest.h>

using namespace ks;
using namespace ks::editor;

namespace {

QString readText(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
}

// One line per node/transition, so a mismatch shows which element differs.
std::string describe(const QVector<Node> &nodes)
{
    std::string s;
    for (const auto &n : nodes)
        s += QStringLiteral("%1 %2 kind=%3 parent=%4 entry=[%5] during=[%6] exit=[%7] comment=[%8]\n")
                 .arg(n.id, n.name).arg(int(n.kind)).arg(n.parent, n.entry, n.during, n.exit, n.comment)
                 .toStdString();
    return s;
}

std::string describe(const QVector<Transition> &ts)
{
    std::string s;
    for (const auto &t : ts)
        s += QStringLiteral("%1 %2->%3 p%4 after=%5 guard=[%6] action=[%7] comment=[%8]\n")
                 .arg(t.id, t.source, t.target).arg(t.priority).arg(t.after_ms).arg(t.guard, t.action, t.comment)
                 .toStdString();
    return s;
}

} // namespace

TEST(ImportC, TheBundledTemplateBecomesTheTemplateChart)
{
    const QString path = QStringLiteral(KS_TEST_SOURCE_DIR "/resources/controllers/template.c");
    const codegen::ImportResult r = codegen::importTemplateC(readText(path), path);
    ASSERT_TRUE(r.ok) << "import failed";
    EXPECT_TRUE(r.unmapped.isEmpty()) << "unmapped: " << r.unmapped.join(QLatin1Char('\n')).toStdString();
    const ChartLoadResult chart =
        loadChartFile(QStringLiteral(KS_TEST_SOURCE_DIR "/resources/charts/template.scxml"));
    ASSERT_TRUE(chart.ok);
    EXPECT_EQ(describe(r.chart.nodes), describe(chart.chart.nodes))
        << "states, superstate and history should match";
    EXPECT_EQ(describe(r.chart.transitions), describe(chart.chart.transitions))
        << "transitions, guards, actions and priorities should match";
    EXPECT_EQ(r.chart.variables, chart.chart.variables) << "variables and constants should match";
    EXPECT_TRUE(validateChart(r.chart).isEmpty()) << "the imported chart should validate clean";
}

TEST(ImportC, CodeThatDoesNotFitIsListedWithItsLine)
{
    const QString c = QStringLiteral(
        "#include \"kobukiNavigationStatechart.h\"\n"
        "typedef enum { A = 0, B } robotState_t;\n"
        "void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance,\n"
        "    const int32_t netAngle, const KobukiSensors_t sensors, const accelerometer_t accelAxes,\n"
        "    int16_t * const pRightWheelSpeed, int16_t * const pLeftWheelSpeed, const bool isSimulator)\n"
        "{\n"
        "    static robotState_t state = A;\n"
        "    int16_t leftWheelSpeed = 0;\n"
        "    int16_t rightWheelSpeed = 0;\n"
        "    int scratch = 3;\n"
        "    if (state == A) {\n"
        "        if (netDistance > 100) { state = B; }\n"
        "    } else if (state == B) {\n"
        "        if (netAngle > 5) state = A; else state = B;\n"
        "    }\n"
        "    printf(\"hi\");\n"
        "    switch (state) { case B: leftWheelSpeed = 10; break; default: leftWheelSpeed = 5; break; }\n"
        "    *pLeftWheelSpeed = leftWheelSpeed;\n"
        "    *pRightWheelSpeed = rightWheelSpeed;\n"
        "}\n");
    const codegen::ImportResult r = codegen::importTemplateC(c);
    ASSERT_TRUE(r.ok);
    const QString all = r.unmapped.join(QLatin1Char('\n'));
    EXPECT_TRUE(all.contains(QStringLiteral("line 10:")) && all.contains(QStringLiteral("scratch")))
        << all.toStdString();
    EXPECT_TRUE(all.contains(QStringLiteral("line 16:"))) << "printf outside the sections: " << all.toStdString();
    EXPECT_TRUE(all.contains(QStringLiteral("default state action"))) << all.toStdString();
    const QString b = r.chart.nodeByName(QStringLiteral("B"));
    const auto out = r.chart.outgoing(b);
    ASSERT_EQ(out.size(), 2) << "B has an if and an else";
    EXPECT_EQ(out[0]->guard, QStringLiteral("netAngle > 5"));
    EXPECT_TRUE(out[1]->guard.isEmpty()) << "the else branch becomes an unguarded, lower-priority transition";
    EXPECT_EQ(r.chart.node(b)->during, QStringLiteral("leftWheelSpeed = 10;"));
}

TEST(ImportC, NotATemplateShapedFileIsAClearError)
{
    const codegen::ImportResult r = codegen::importTemplateC(QStringLiteral("int main(void) { return 0; }"),
                                                             QStringLiteral("x.c"));
    EXPECT_FALSE(r.ok);
    ASSERT_FALSE(r.diagnostics.isEmpty());
    EXPECT_TRUE(r.diagnostics.first().message.contains(QStringLiteral("enum"))) << r.diagnostics.first().format().toStdString();
}

TEST(ImportC, ImportedChartGeneratesCompilableCode)
{
    const QString path = QStringLiteral(KS_TEST_SOURCE_DIR "/resources/controllers/template.c");
    const codegen::ImportResult r = codegen::importTemplateC(readText(path), path);
    const auto g = codegen::generateC(r.chart);
    EXPECT_TRUE(g.ok);
    EXPECT_TRUE(g.text.contains(QStringLiteral("static robotState_t unpausedState = DRIVE;")))
        << "the template's history variable keeps its name";
}
