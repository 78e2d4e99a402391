// chart_model_test.cpp - document edits and undo/redo, tidy layout, and validation findings.
#include "ks/editor/chart_document.h"
#include "ks/editor/chart_layout.h"
#include "ks/editor/chart_validation.h"

#include <gtest/gtest.h>

using namespace ks::editor;

namespace {

// A tiny valid chart: initial -> A -(B0)-> PAUSE_B -(!B0)-> A.
struct SmallChart {
    ChartDocument doc;
    QString init, a, b, t1, t2, t3;
    SmallChart()
    {
        init = doc.addPseudoState(NodeKind::Initial, QString(), {0, 0});
        a = doc.addState(QStringLiteral("A"), QString(), {50, 0, 160, 60});
        b = doc.addState(QStringLiteral("PAUSE_B"), QString(), {300, 0, 160, 60});
        t1 = doc.addTransition(init, a);
        t2 = doc.addTransition(a, b);
        t3 = doc.addTransition(b, a);
        doc.setField(t2, ChartField::Guard, QStringLiteral("sensors.buttons.B0"));
        doc.setField(t3, ChartField::Guard, QStringLiteral("!sensors.buttons.B0"));
    }
};

bool hasCode(const ChartDiagnostics &d, const QString &code, const QString &element = QString())
{
    for (const auto &x : d)
        if (x.code == code && (element.isEmpty() || x.element == element))
            return true;
    return false;
}

QString listOf(const ChartDiagnostics &d)
{
    QString s;
    for (const auto &x : d)
        s += x.format() + QLatin1Char('\n');
    return s;
}

} // namespace

TEST(ChartDocument, AddStateIsOneUndoStepAndUndoRestoresTheChart)
{
    ChartDocument doc;
    const Chart empty = doc.chart();
    const QString id = doc.addState(QStringLiteral("DRIVE"), QString(), {0, 0, 160, 60});
    ASSERT_FALSE(id.isEmpty());
    EXPECT_EQ(doc.undoStack()->count(), 1) << "adding a state should be exactly one undo step";
    EXPECT_EQ(doc.chart().node(id)->name, QStringLiteral("DRIVE"));
    doc.undoStack()->undo();
    EXPECT_EQ(doc.chart(), empty) << "undo should remove the state again";
    doc.undoStack()->redo();
    ASSERT_NE(doc.chart().node(id), nullptr) << "redo should bring the state back with the same id";
}

TEST(ChartDocument, NewStatesGetUniqueNamesAndIds)
{
    ChartDocument doc;
    const QString a = doc.addState(QStringLiteral("DRIVE"), QString(), {});
    const QString b = doc.addState(QStringLiteral("DRIVE"), QString(), {});
    EXPECT_NE(a, b);
    EXPECT_EQ(doc.chart().node(b)->name, QStringLiteral("DRIVE_2"))
        << "a second state called DRIVE should be renamed so enum values stay unique";
}

TEST(ChartDocument, RenameRefusesNamesThatAreNotCIdentifiers)
{
    SmallChart s;
    QString err;
    EXPECT_FALSE(s.doc.setField(s.a, ChartField::Name, QStringLiteral("2 fast"), &err));
    EXPECT_TRUE(err.contains(QStringLiteral("C identifier"))) << err.toStdString();
    EXPECT_FALSE(s.doc.setField(s.a, ChartField::Name, QStringLiteral("PAUSE_B"), &err))
        << "renaming onto another state's name should be refused";
    EXPECT_TRUE(s.doc.setField(s.a, ChartField::Name, QStringLiteral("FORWARD"), &err));
    EXPECT_EQ(s.doc.chart().node(s.a)->name, QStringLiteral("FORWARD"));
    s.doc.undoStack()->undo();
    EXPECT_EQ(s.doc.chart().node(s.a)->name, QStringLiteral("A")) << "undo should restore the old name";
}

TEST(ChartDocument, DeletingAStateDeletesItsChildrenAndTransitions)
{
    SmallChart s;
    const QString inner = s.doc.addState(QStringLiteral("INNER"), s.b, {});
    s.doc.removeElements({s.b});
    EXPECT_EQ(s.doc.chart().node(s.b), nullptr);
    EXPECT_EQ(s.doc.chart().node(inner), nullptr) << "children go with their superstate";
    EXPECT_EQ(s.doc.chart().transition(s.t2), nullptr) << "transitions into it go too";
    EXPECT_EQ(s.doc.chart().transition(s.t3), nullptr) << "transitions out of it go too";
    EXPECT_FALSE(s.doc.layout().nodes.contains(s.b)) << "its layout entry goes too";
    s.doc.undoStack()->undo();
    EXPECT_NE(s.doc.chart().transition(s.t3), nullptr) << "undo should restore the transitions";
}

TEST(ChartDocument, MovesOfOneDragMergeIntoOneUndoStepAndNeverTouchTheMeaning)
{
    SmallChart s;
    const Chart before = s.doc.chart();
    const int steps = s.doc.undoStack()->count();
    const int drag = s.doc.newDragId();
    for (int i = 0; i < 10; ++i)
        s.doc.moveNodes({s.a}, {5, 3}, drag);
    EXPECT_EQ(s.doc.undoStack()->count(), steps + 1) << "ten moves of one drag should be one undo step";
    EXPECT_EQ(s.doc.layout().nodes.value(s.a).topLeft(), QPointF(100, 30));
    EXPECT_EQ(s.doc.chart(), before) << "moving a state must not change the chart's meaning";
    s.doc.moveNodes({s.a}, {1, 1}, s.doc.newDragId());
    EXPECT_EQ(s.doc.undoStack()->count(), steps + 2) << "a new drag should be a new undo step";
    s.doc.undoStack()->undo();
    s.doc.undoStack()->undo();
    EXPECT_EQ(s.doc.layout().nodes.value(s.a).topLeft(), QPointF(50, 0));
}

TEST(ChartDocument, MovingASuperstateMovesItsChildren)
{
    ChartDocument doc;
    const QString outer = doc.addState(QStringLiteral("RUNNING"), QString(), {0, 0, 400, 200});
    const QString inner = doc.addState(QStringLiteral("DRIVE"), outer, {20, 40, 160, 60});
    doc.moveNodes({outer}, {100, 0}, doc.newDragId());
    EXPECT_EQ(doc.layout().nodes.value(inner).x(), 120.0);
}

TEST(ChartDocument, PrioritiesStayDistinctAndReorder)
{
    SmallChart s;
    const QString c = s.doc.addState(QStringLiteral("C"), QString(), {});
    const QString t4 = s.doc.addTransition(s.a, c);
    EXPECT_EQ(s.doc.chart().transition(t4)->priority, 2) << "a new transition goes last";
    s.doc.setPriority(t4, 1);
    EXPECT_EQ(s.doc.chart().transition(t4)->priority, 1);
    EXPECT_EQ(s.doc.chart().transition(s.t2)->priority, 2) << "the other transition moves down";
    s.doc.removeElements({t4});
    EXPECT_EQ(s.doc.chart().transition(s.t2)->priority, 1) << "priorities close up after a delete";
}

TEST(ChartDocument, PseudoStatesHaveOneDefaultTransition)
{
    SmallChart s;
    EXPECT_TRUE(s.doc.addTransition(s.init, s.b).isEmpty())
        << "an initial state should not get a second transition";
    EXPECT_TRUE(s.doc.addPseudoState(NodeKind::Initial, QString(), {}).isEmpty())
        << "the top level should not get a second initial state";
    EXPECT_TRUE(s.doc.addTransition(s.a, s.init).isEmpty())
        << "no transition may lead into an initial state";
}

TEST(ChartDocument, CopyPasteMakesFreshIdsAndNames)
{
    SmallChart s;
    const ChartSnapshot frag = s.doc.copy({s.a, s.b});
    EXPECT_EQ(frag.chart.transitions.size(), 2) << "the transitions between copied states are copied";
    const QStringList created = s.doc.paste(frag, {0, 100});
    EXPECT_EQ(created.size(), 4);
    QStringList names;
    for (const auto &n : s.doc.chart().nodes)
        if (n.kind == NodeKind::State)
            names << n.name;
    EXPECT_TRUE(names.contains(QStringLiteral("A_2")) && names.contains(QStringLiteral("PAUSE_B_2")))
        << names.join(QLatin1Char(',')).toStdString();
    EXPECT_EQ(s.doc.undoStack()->command(s.doc.undoStack()->count() - 1)->text(), QStringLiteral("Paste"));
    s.doc.undoStack()->undo();
    EXPECT_EQ(s.doc.chart().nodes.size(), 3) << "undoing a paste removes everything it added";
}

TEST(ChartDocument, SetParentRefusesCycles)
{
    ChartDocument doc;
    const QString outer = doc.addState(QStringLiteral("OUTER"), QString(), {});
    const QString inner = doc.addState(QStringLiteral("INNER"), outer, {});
    EXPECT_FALSE(doc.setParent(outer, inner)) << "a state cannot be put inside its own child";
    EXPECT_TRUE(doc.setParent(inner, QString()));
    EXPECT_TRUE(doc.chart().node(inner)->parent.isEmpty());
}

TEST(ChartLayout, TidyLayoutPlacesEveryNodeOnTheGridAndChildrenInsideSuperstates)
{
    SmallChart s;
    const QString outer = s.doc.addState(QStringLiteral("RUNNING"), QString(), {});
    const QString inner = s.doc.addState(QStringLiteral("IN"), outer, {});
    s.doc.addPseudoState(NodeKind::Initial, outer, {});
    const Layout l = tidyLayout(s.doc.chart());
    for (const auto &n : s.doc.chart().nodes) {
        ASSERT_TRUE(l.nodes.contains(n.id)) << n.id.toStdString() << " has no place";
        EXPECT_EQ(std::fmod(l.nodes[n.id].x(), kGridSize), 0.0) << n.id.toStdString() << " is off grid";
    }
    EXPECT_TRUE(l.nodes[outer].contains(l.nodes[inner]))
        << "a child state should be drawn inside its superstate";
    EXPECT_FALSE(l.nodes[s.a].intersects(l.nodes[s.b])) << "states should not overlap";
}

TEST(ChartValidation, ASoundChartHasNoFindings)
{
    SmallChart s;
    const auto d = validateChart(s.doc.chart());
    EXPECT_TRUE(d.isEmpty()) << listOf(d).toStdString();
}

TEST(ChartValidation, MissingInitialStateIsAnError)
{
    ChartDocument doc;
    doc.addState(QStringLiteral("A"), QString(), {});
    const auto d = validateChart(doc.chart());
    EXPECT_TRUE(hasCode(d, QStringLiteral("no-initial"))) << listOf(d).toStdString();
    EXPECT_TRUE(hasErrors(d));
}

TEST(ChartValidation, UnreachableStateAndStateWithNoWayOutAreReported)
{
    SmallChart s;
    const QString lonely = s.doc.addState(QStringLiteral("LONELY"), QString(), {});
    const QString trap = s.doc.addState(QStringLiteral("TRAP"), QString(), {});
    const QString t = s.doc.addTransition(s.a, trap);
    s.doc.setField(t, ChartField::Guard, QStringLiteral("sensors.cliffLeft"));
    const auto d = validateChart(s.doc.chart());
    EXPECT_TRUE(hasCode(d, QStringLiteral("unreachable"), lonely)) << listOf(d).toStdString();
    EXPECT_TRUE(hasCode(d, QStringLiteral("no-way-out"), trap)) << listOf(d).toStdString();
    EXPECT_FALSE(hasCode(d, QStringLiteral("unreachable"), s.b)) << "PAUSE_B is reachable";
}

TEST(ChartValidation, StateFromWhichPauseIsUnreachableIsReported)
{
    SmallChart s;
    const QString c = s.doc.addState(QStringLiteral("C"), QString(), {});
    const QString d1 = s.doc.addState(QStringLiteral("D"), QString(), {});
    const QString ta = s.doc.addTransition(s.a, c);
    s.doc.setField(ta, ChartField::Guard, QStringLiteral("netDistance > 100"));
    s.doc.addTransition(c, d1);
    s.doc.addTransition(d1, c); // C <-> D forever, never back to PAUSE_B
    const auto d = validateChart(s.doc.chart());
    EXPECT_TRUE(hasCode(d, QStringLiteral("pause-unreachable"), c)) << listOf(d).toStdString();
    EXPECT_FALSE(hasCode(d, QStringLiteral("pause-unreachable"), s.a)) << listOf(d).toStdString();
}

TEST(ChartValidation, GuardsThatCanBeTrueTogetherAreReported)
{
    SmallChart s;
    const QString c = s.doc.addState(QStringLiteral("C"), QString(), {});
    const QString same = s.doc.addTransition(s.a, c);
    s.doc.setField(same, ChartField::Guard, QStringLiteral("sensors.buttons.B0 "));
    auto d = validateChart(s.doc.chart());
    EXPECT_TRUE(hasCode(d, QStringLiteral("overlap"), same))
        << "a second transition with the same guard never fires: " << listOf(d).toStdString();

    SmallChart e;
    const QString c2 = e.doc.addState(QStringLiteral("C"), QString(), {});
    e.doc.setField(e.t2, ChartField::Guard, QString()); // A -> PAUSE_B always
    const QString later = e.doc.addTransition(e.a, c2);
    e.doc.setField(later, ChartField::Guard, QStringLiteral("netAngle > 10"));
    d = validateChart(e.doc.chart());
    EXPECT_TRUE(hasCode(d, QStringLiteral("overlap"), later))
        << "an unguarded transition before others shadows them: " << listOf(d).toStdString();
}

TEST(ChartValidation, BadAndDuplicateNamesAreErrors)
{
    Chart c;
    c.nodes = {{QStringLiteral("I1"), QString(), NodeKind::Initial, QString(), {}, {}, {}, {}},
               {QStringLiteral("S1"), QStringLiteral("state"), NodeKind::State, QString(), {}, {}, {}, {}},
               {QStringLiteral("S2"), QStringLiteral("X"), NodeKind::State, QString(), {}, {}, {}, {}},
               {QStringLiteral("S3"), QStringLiteral("X"), NodeKind::State, QString(), {}, {}, {}, {}}};
    c.transitions = {{QStringLiteral("T1"), QStringLiteral("I1"), QStringLiteral("S2"), 1, {}, 0, {}, {}}};
    const auto d = validateChart(c);
    bool reserved = false, dup = false;
    for (const auto &x : d) {
        reserved = reserved || (x.element == QLatin1String("S1") && x.code == QLatin1String("name"));
        dup = dup || (x.element == QLatin1String("S3") && x.code == QLatin1String("name"));
    }
    EXPECT_TRUE(reserved) << "a state called 'state' clashes with the generated variable: "
                          << listOf(d).toStdString();
    EXPECT_TRUE(dup) << "two states called X should be an error: " << listOf(d).toStdString();
}
