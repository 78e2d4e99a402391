// codegen_test.cpp - golden files, both compilers, anchors <-> lines, compiler errors mapped to elements.
#include "ks/codegen/chart_to_c.h"
#include "ks/codegen/codegen.h"
#include "ks/editor/chart_document.h"
#include "ks/editor/chart_file.h"

#include <QCoreApplication>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>

#include <gtest/gtest.h>

using namespace ks;
using namespace ks::editor;

namespace {

QString src(const QString &rel)
{
    return QStringLiteral(KS_TEST_SOURCE_DIR "/") + rel;
}

QString readText(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
}

QString listOf(const ChartDiagnostics &d)
{
    QString s;
    for (const auto &x : d)
        s += x.format() + QLatin1Char('\n');
    return s;
}

codegen::GeneratedCode generateBundled(const QString &name)
{
    const ChartLoadResult r = loadChartFile(src(QStringLiteral("resources/charts/") + name + QStringLiteral(".scxml")));
    EXPECT_TRUE(r.ok) << listOf(r.diagnostics).toStdString();
    codegen::CodegenOptions o;
    o.sourceName = name + QStringLiteral(".scxml");
    return codegen::generateC(r.chart, o);
}

// Runs a compiler on a file; returns its exit code and puts its output in *log.
int compile(const QString &cc, const QStringList &flags, const QString &file, QString *log)
{
    QTemporaryDir dir;
    QProcess p;
    p.setProcessChannelMode(QProcess::MergedChannels);
    p.start(cc, flags + QStringList{QStringLiteral("-I") + src(QStringLiteral("nav/include")),
                                    QStringLiteral("-c"), file, QStringLiteral("-o"),
                                    dir.filePath(QStringLiteral("out.o"))});
    if (!p.waitForStarted(10000)) {
        *log = cc + QStringLiteral(" could not be started (is it installed?)");
        return -1;
    }
    p.waitForFinished(120000);
    *log = QString::fromLocal8Bit(p.readAll());
    return p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
}

// A chart built through the document, for mapping tests.
struct Doc {
    ChartDocument doc;
    QString a, b, t;
    Doc()
    {
        const QString init = doc.addPseudoState(NodeKind::Initial, QString(), {});
        a = doc.addState(QStringLiteral("PAUSE_A"), QString(), {0, 0, 160, 60});
        b = doc.addState(QStringLiteral("B"), QString(), {300, 0, 160, 60});
        doc.addTransition(init, a);
        t = doc.addTransition(a, b);
        doc.setField(t, ChartField::Guard, QStringLiteral("sensors.buttons.B0"));
        const QString back = doc.addTransition(b, a);
        doc.setField(back, ChartField::Guard, QStringLiteral("sensors.buttons.B1"));
        doc.setField(b, ChartField::During, QStringLiteral("leftWheelSpeed = 50;"));
    }
};

} // namespace

class Golden : public ::testing::TestWithParam<const char *> {
public:
    static void SetUpTestSuite()
    {
        static int argc = 1;
        static char arg0[] = "ks_codegen_test";
        static char *argv[] = {arg0, nullptr};
        if (!QCoreApplication::instance())
            new QCoreApplication(argc, argv);
    }
protected:
    QString golden() const { return src(QStringLiteral("tests/editor/golden/%1.c").arg(QLatin1String(GetParam()))); }
};

TEST_P(Golden, GeneratedCodeEqualsTheCommittedGoldenFile)
{
    const auto g = generateBundled(QString::fromLatin1(GetParam()));
    ASSERT_TRUE(g.ok) << listOf(g.diagnostics).toStdString();
    const QString expected = readText(golden());
    ASSERT_FALSE(expected.isEmpty()) << "missing golden file " << golden().toStdString();
    const QStringList a = g.text.split(QLatin1Char('\n'));
    const QStringList b = expected.split(QLatin1Char('\n'));
    for (int i = 0; i < std::min(a.size(), b.size()); ++i)
        ASSERT_EQ(a[i].toStdString(), b[i].toStdString())
            << "generated C for " << GetParam() << " differs from the golden file at line " << i + 1
            << "; if the change is intended, regenerate with 'kobuki-studio codegen "
               "resources/charts/" << GetParam() << ".scxml -o " << golden().toStdString() << "'";
    EXPECT_EQ(a.size(), b.size()) << "the generated C has a different number of lines";
}

TEST_P(Golden, CompilesWarningFreeWithHostGcc)
{
    QString log;
    const int rc = compile(QStringLiteral(KS_TEST_HOST_CC),
                           {QStringLiteral("-std=c99"), QStringLiteral("-Wall"), QStringLiteral("-Wextra"),
                            QStringLiteral("-Wpedantic"), QStringLiteral("-Werror")},
                           golden(), &log);
    EXPECT_EQ(rc, 0) << "gcc rejected " << golden().toStdString() << ":\n" << log.toStdString();
}

TEST_P(Golden, CompilesWarningFreeWithTheArmCrossCompiler)
{
    QString log;
    const int rc = compile(QStringLiteral(KS_TEST_ARM_CC),
                           {QStringLiteral("-Wall"), QStringLiteral("-Wextra"), QStringLiteral("-Werror"),
                            QStringLiteral("-march=armv7-a"), QStringLiteral("-mfloat-abi=softfp")},
                           golden(), &log);
    EXPECT_EQ(rc, 0) << "arm-linux-gnueabi-gcc rejected " << golden().toStdString() << ":\n"
                     << log.toStdString();
}

TEST_P(Golden, AnchorsMapEveryStateAndTransitionBothWays)
{
    const ChartLoadResult r = loadChartFile(
        src(QStringLiteral("resources/charts/%1.scxml").arg(QLatin1String(GetParam()))));
    const auto g = generateBundled(QString::fromLatin1(GetParam()));
    ASSERT_TRUE(g.ok);
    const QStringList lines = g.text.split(QLatin1Char('\n'));
    for (const auto &t : r.chart.transitions) {
        const Node *src = r.chart.node(t.source);
        if (src->kind != NodeKind::State)
            continue; // default transitions of pseudo-states become initial values, not blocks
        const auto ls = g.linesOfElement(t.id);
        ASSERT_FALSE(ls.isEmpty()) << "transition " << t.id.toStdString() << " has no lines";
        for (int l : ls)
            EXPECT_EQ(g.elementAtLine(l), t.id) << "line " << l << " should map back to " << t.id.toStdString();
        bool assigns = false;
        for (int l : ls)
            assigns = assigns || lines[l - 1].contains(QStringLiteral("state = "));
        EXPECT_TRUE(assigns) << "the lines of " << t.id.toStdString() << " should include its state change";
    }
    for (const auto &l : r.chart.leaves())
        EXPECT_GE(g.linesOfElement(l).size(), 1) << "state " << l.toStdString() << " has no lines";
    EXPECT_EQ(codegen::AnchorMap::fromText(readText(golden())).spans(), g.anchors.spans())
        << "the map read from a file on disk should equal the generator's";
}

INSTANTIATE_TEST_SUITE_P(Charts, Golden, ::testing::Values("template", "pause_resume"));

TEST(Codegen, MovingAStateDoesNotChangeTheGeneratedC)
{
    Doc d;
    const QString before = codegen::generateC(d.doc.chart()).text;
    d.doc.moveNodes({d.a}, {123, 45}, d.doc.newDragId());
    EXPECT_EQ(codegen::generateC(d.doc.chart()).text, before);
}

TEST(Codegen, ChartWithErrorsGivesDiagnosticsAndNoCode)
{
    ChartDocument doc;
    doc.addState(QStringLiteral("A"), QString(), {});
    const auto g = codegen::generateC(doc.chart());
    EXPECT_FALSE(g.ok);
    EXPECT_TRUE(g.text.isEmpty());
    EXPECT_TRUE(hasErrors(g.diagnostics)) << "a chart without initial state cannot be generated";
}

TEST(Codegen, AfterTriggersCountCallsTimesThePeriod)
{
    Doc d;
    d.doc.setAfter(d.t, 400);
    codegen::CodegenOptions o;
    o.controlPeriod_ms = 50;
    const auto g = codegen::generateC(d.doc.chart(), o);
    ASSERT_TRUE(g.ok) << listOf(g.diagnostics).toStdString();
    EXPECT_TRUE(g.text.contains(QStringLiteral("#define KS_CONTROL_PERIOD_MS 50")));
    EXPECT_TRUE(g.text.contains(QStringLiteral("timeInState_ms >= 400u && (sensors.buttons.B0)")))
        << g.text.toStdString();
    EXPECT_TRUE(g.text.contains(QStringLiteral("ticksInState = 0;")))
        << "entering a state must restart its timer";
}

TEST(Codegen, CompilerErrorsMapToTheGuardOrActionTheyComeFrom)
{
    Golden::SetUpTestSuite();
    Doc d;
    d.doc.setField(d.t, ChartField::Guard, QStringLiteral("sensors.buttons.B7"));
    d.doc.setField(d.b, ChartField::During, QStringLiteral("leftWheelSpeed = undefinedThing;"));
    const auto g = codegen::generateC(d.doc.chart());
    ASSERT_TRUE(g.ok) << listOf(g.diagnostics).toStdString();
    const auto errs = codegen::checkCompiles(g);
    bool guard = false, during = false;
    for (const auto &e : errs) {
        guard = guard || (e.element == d.t && e.field == QLatin1String("guard") && e.severity == Severity::Error);
        during = during || (e.element == d.b && e.field == QLatin1String("during"));
    }
    EXPECT_TRUE(guard) << "the bad field B7 should be reported on the transition's guard:\n"
                       << listOf(errs).toStdString();
    EXPECT_TRUE(during) << "the undeclared name should be reported on B's during action:\n"
                        << listOf(errs).toStdString();
}

TEST(Codegen, ACorrectChartHasNoCompilerFindings)
{
    Golden::SetUpTestSuite();
    Doc d;
    const auto errs = codegen::checkCompiles(codegen::generateC(d.doc.chart()));
    EXPECT_TRUE(errs.isEmpty()) << listOf(errs).toStdString();
}

TEST(Codegen, EntryExitAndSuperstateTimersAreGenerated)
{
    Doc d;
    const QString outer = d.doc.addState(QStringLiteral("OUTER"), QString(), {});
    const QString in = d.doc.addState(QStringLiteral("IN"), outer, {});
    const QString init = d.doc.addPseudoState(NodeKind::Initial, outer, {});
    d.doc.addTransition(init, in);
    const QString go = d.doc.addTransition(d.b, outer);
    d.doc.setField(go, ChartField::Guard, QStringLiteral("netDistance > 10"));
    const QString leave = d.doc.addTransition(outer, d.a);
    d.doc.setAfter(leave, 1000);
    d.doc.setField(outer, ChartField::Entry, QStringLiteral("leftWheelSpeed = 1;"));
    d.doc.setField(outer, ChartField::Exit, QStringLiteral("rightWheelSpeed = 2;"));
    d.doc.setField(in, ChartField::Exit, QStringLiteral("rightWheelSpeed = 3;"));
    const auto g = codegen::generateC(d.doc.chart());
    ASSERT_TRUE(g.ok) << listOf(g.diagnostics).toStdString();
    EXPECT_TRUE(g.text.contains(QStringLiteral("ticksIn_OUTER * KS_CONTROL_PERIOD_MS >= 1000u")));
    EXPECT_TRUE(g.text.contains(QStringLiteral("if (KS_IN_OUTER(state) && !(started && KS_IN_OUTER(previousState))) {")));
    EXPECT_TRUE(g.text.contains(QStringLiteral("if (started && KS_IN_OUTER(previousState) && !KS_IN_OUTER(state)) {")));
    QTemporaryDir dir;
    const QString file = dir.filePath(QStringLiteral("x.c"));
    QFile f(file);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(g.text.toUtf8());
    f.close();
    QString log;
    EXPECT_EQ(compile(QStringLiteral(KS_TEST_HOST_CC),
                      {QStringLiteral("-Wall"), QStringLiteral("-Wextra"), QStringLiteral("-Werror")}, file, &log),
              0)
        << log.toStdString() << g.text.toStdString();
}

TEST(Codegen, ChartToCWritesAFileFromAChartPath)
{
    QTemporaryDir dir;
    const std::string out = dir.filePath(QStringLiteral("k.c")).toStdString();
    std::string err;
    ASSERT_TRUE(codegen::chartToC(src(QStringLiteral("resources/charts/template.scxml")).toStdString(), out, &err))
        << err;
    EXPECT_TRUE(readText(QString::fromStdString(out)).contains(QStringLiteral("@ks:state")));
    EXPECT_TRUE(codegen::isChartPath("a/b/x.SCXML"));
    EXPECT_FALSE(codegen::isChartPath("a/b/x.c"));
    EXPECT_FALSE(codegen::chartToC("/nonexistent.scxml", out, &err));
    EXPECT_NE(err.find("/nonexistent.scxml"), std::string::npos) << "the error should name the file: " << err;
}
