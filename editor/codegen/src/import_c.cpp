// import_c.cpp - a small C statement parser and the template-shape recogniser behind importTemplateC.
#include "ks/codegen/import_c.h"

#include "ks/editor/chart_layout.h"

#include <QRegularExpression>
#include <QSet>

#include <memory>

namespace ks::codegen {

using editor::Chart;
using editor::Node;
using editor::NodeKind;
using editor::Transition;
using editor::Variable;

namespace {

// ---- a tiny statement parser (enough for the template's shape) --------------------------------

struct Stmt {
    enum Kind { Block, If, Switch, Case, Default, Break, Simple } kind = Simple;
    QString text;      // Simple: the statement without ';'; Case: the label; If/Switch: the condition
    QString source;    // the original source text of the whole statement
    int line = 0;
    std::vector<std::unique_ptr<Stmt>> body;   // Block, Switch: statements; If: [then, else?]
};

class Parser {
public:
    explicit Parser(const QString &s) : m_s(s) {}

    int lineAt(int pos) const { return int(m_s.left(pos).count(QLatin1Char('\n'))) + 1; }

    void ws()
    {
        while (m_p < m_s.size() && m_s[m_p].isSpace())
            ++m_p;
    }

    bool keyword(const char *kw)
    {
        const QString k = QString::fromLatin1(kw);
        if (!m_s.mid(m_p, k.size()).startsWith(k))
            return false;
        const int e = m_p + int(k.size());
        if (e < m_s.size() && (m_s[e].isLetterOrNumber() || m_s[e] == QLatin1Char('_')))
            return false;
        m_p = e;
        return true;
    }

    // Index after the bracket matching the one at m_p, or -1.
    int matching(int pos, QChar open, QChar close) const
    {
        int depth = 0;
        for (int i = pos; i < m_s.size(); ++i) {
            const QChar c = m_s[i];
            if (c == QLatin1Char('"') || c == QLatin1Char('\'')) {
                for (++i; i < m_s.size() && m_s[i] != c; ++i)
                    if (m_s[i] == QLatin1Char('\\'))
                        ++i;
                continue;
            }
            if (c == open)
                ++depth;
            else if (c == close && --depth == 0)
                return i + 1;
        }
        return -1;
    }

    bool paren(QString &out)
    {
        ws();
        if (m_p >= m_s.size() || m_s[m_p] != QLatin1Char('('))
            return false;
        const int e = matching(m_p, QLatin1Char('('), QLatin1Char(')'));
        if (e < 0)
            return false;
        out = m_s.mid(m_p + 1, e - m_p - 2).simplified();
        m_p = e;
        return true;
    }

    std::unique_ptr<Stmt> statement(int depth = 0)
    {
        ws();
        if (m_p >= m_s.size() || depth > 200)
            return nullptr;
        auto st = std::make_unique<Stmt>();
        const int start = m_p;
        st->line = lineAt(m_p);
        if (m_s[m_p] == QLatin1Char('{')) {
            st->kind = Stmt::Block;
            ++m_p;
            while (true) {
                ws();
                if (m_p >= m_s.size())
                    return nullptr;
                if (m_s[m_p] == QLatin1Char('}')) {
                    ++m_p;
                    break;
                }
                auto c = statement(depth + 1);
                if (!c)
                    return nullptr;
                st->body.push_back(std::move(c));
            }
        } else if (keyword("if")) {
            st->kind = Stmt::If;
            if (!paren(st->text))
                return nullptr;
            auto then = statement(depth + 1);
            if (!then)
                return nullptr;
            st->body.push_back(std::move(then));
            const int save = m_p;
            ws();
            if (keyword("else")) {
                auto els = statement(depth + 1);
                if (!els)
                    return nullptr;
                st->body.push_back(std::move(els));
            } else {
                m_p = save;
            }
        } else if (keyword("switch")) {
            st->kind = Stmt::Switch;
            if (!paren(st->text))
                return nullptr;
            auto blk = statement(depth + 1);
            if (!blk || blk->kind != Stmt::Block)
                return nullptr;
            st->body = std::move(blk->body);
        } else if (keyword("case")) {
            st->kind = Stmt::Case;
            const int colon = m_s.indexOf(QLatin1Char(':'), m_p);
            if (colon < 0)
                return nullptr;
            st->text = m_s.mid(m_p, colon - m_p).simplified();
            m_p = colon + 1;
        } else if (keyword("default")) {
            ws();
            if (m_p < m_s.size() && m_s[m_p] == QLatin1Char(':'))
                ++m_p;
            st->kind = Stmt::Default;
        } else if (keyword("break")) {
            ws();
            if (m_p < m_s.size() && m_s[m_p] == QLatin1Char(';'))
                ++m_p;
            st->kind = Stmt::Break;
        } else {
            // A simple statement: up to ';' outside brackets.
            int i = m_p;
            for (; i < m_s.size(); ++i) {
                const QChar c = m_s[i];
                if (c == QLatin1Char('(')) {
                    i = matching(i, QLatin1Char('('), QLatin1Char(')')) - 1;
                } else if (c == QLatin1Char('{')) {
                    i = matching(i, QLatin1Char('{'), QLatin1Char('}')) - 1;
                } else if (c == QLatin1Char('"') || c == QLatin1Char('\'')) {
                    for (++i; i < m_s.size() && m_s[i] != c; ++i)
                        if (m_s[i] == QLatin1Char('\\'))
                            ++i;
                } else if (c == QLatin1Char(';') || c == QLatin1Char('}')) {
                    break;
                }
                if (i < 0)
                    return nullptr;
            }
            if (i >= m_s.size() || m_s[i] != QLatin1Char(';'))
                return nullptr;
            st->kind = Stmt::Simple;
            st->text = m_s.mid(m_p, i - m_p).simplified();
            m_p = i + 1;
        }
        st->source = m_s.mid(start, m_p - start);
        return st;
    }

    int pos() const { return m_p; }
    void setPos(int p) { m_p = p; }

private:
    const QString &m_s;
    int m_p = 0;
};

QString stripComments(const QString &s)
{
    QString out = s;
    for (int i = 0; i < out.size(); ++i) {
        const QChar c = out[i];
        if (c == QLatin1Char('"') || c == QLatin1Char('\'')) {
            for (++i; i < out.size() && out[i] != c; ++i)
                if (out[i] == QLatin1Char('\\'))
                    ++i;
        } else if (c == QLatin1Char('/') && i + 1 < out.size() && out[i + 1] == QLatin1Char('*')) {
            int e = out.indexOf(QLatin1String("*/"), i + 2);
            e = e < 0 ? int(out.size()) : e + 2;
            for (int k = i; k < e; ++k)
                if (out[k] != QLatin1Char('\n'))
                    out[k] = QLatin1Char(' ');
            i = e - 1;
        } else if (c == QLatin1Char('/') && i + 1 < out.size() && out[i + 1] == QLatin1Char('/')) {
            for (; i < out.size() && out[i] != QLatin1Char('\n'); ++i)
                out[i] = QLatin1Char(' ');
        }
    }
    return out;
}

// Re-indents a statement's source text: trimmed lines, nested lines keep relative indentation.
QString statementText(const Stmt &s)
{
    QStringList lines = s.source.split(QLatin1Char('\n'));
    int minIndent = 1 << 20;
    for (int i = 1; i < lines.size(); ++i) {
        if (lines[i].trimmed().isEmpty())
            continue;
        int k = 0;
        while (k < lines[i].size() && lines[i][k] == QLatin1Char(' '))
            ++k;
        minIndent = std::min(minIndent, k);
    }
    QStringList out;
    for (int i = 0; i < lines.size(); ++i) {
        QString l = lines[i];
        if (l.trimmed().isEmpty())
            continue;
        out << (i == 0 ? l.trimmed() : l.mid(std::min(minIndent, int(l.size()))).trimmed());
    }
    return out.join(QLatin1Char('\n'));
}

QStringList splitTop(const QString &expr, const QString &op)
{
    QStringList out;
    int depth = 0, start = 0;
    for (int i = 0; i < expr.size(); ++i) {
        const QChar c = expr[i];
        if (c == QLatin1Char('('))
            ++depth;
        else if (c == QLatin1Char(')'))
            --depth;
        else if (depth == 0 && expr.mid(i, op.size()) == op) {
            out << expr.mid(start, i - start).trimmed();
            i += int(op.size()) - 1;
            start = i + 1;
        }
    }
    out << expr.mid(start).trimmed();
    return out;
}

class Importer {
public:
    Importer(const QString &src, const QString &file) : m_raw(src), m_file(file) {}

    ImportResult run()
    {
        m_src = stripComments(m_raw);
        if (!readEnum() || !readFunction()) {
            m_r.ok = false;
            return std::move(m_r);
        }
        m_r.chart.normalizePriorities();
        m_r.chart.sortNodesTreeOrder();
        m_r.layout = editor::tidyLayout(m_r.chart);
        m_r.ok = true;
        return std::move(m_r);
    }

private:
    void fail(int line, const QString &msg, const QString &hint)
    {
        m_r.diagnostics.push_back({editor::Severity::Error, m_file, line, 0, QString(), QString(),
                                   msg, hint, QStringLiteral("import")});
    }
    void unmapped(int line, const QString &what)
    {
        m_r.unmapped << QStringLiteral("line %1: %2").arg(line).arg(what);
    }
    int lineOf(int pos) const { return int(m_src.left(pos).count(QLatin1Char('\n'))) + 1; }

    bool readEnum()
    {
        static const QRegularExpression re(
            QStringLiteral("typedef\\s+enum\\s*\\w*\\s*\\{([^}]*)\\}\\s*(\\w+)\\s*;"));
        auto it = re.globalMatch(m_src);
        while (it.hasNext()) {
            const auto m = it.next();
            QStringList values;
            for (const QString &part : m.captured(1).split(QLatin1Char(','))) {
                const QString v = part.section(QLatin1Char('='), 0, 0).trimmed();
                if (!v.isEmpty())
                    values << v;
            }
            m_enums.insert(m.captured(2), values);
            if (m_stateEnum.isEmpty()) {
                m_stateEnum = m.captured(2);
                m_states = values;
            }
        }
        static const QRegularExpression def(QStringLiteral("^\\s*#\\s*define\\s+(\\w+)\\s+(.+?)\\s*$"),
                                            QRegularExpression::MultilineOption);
        auto d = def.globalMatch(m_src);
        while (d.hasNext()) {
            const auto m = d.next();
            if (m.captured(1).startsWith(QLatin1Char('_')))
                continue;
            Variable v;
            v.id = m_r.chart.nextId(QStringLiteral("V"));
            v.name = m.captured(1);
            v.initial = m.captured(2);
            v.isConstant = true;
            m_r.chart.variables.push_back(v);
        }
        if (m_states.isEmpty()) {
            fail(0, QStringLiteral("no `typedef enum { ... } name;` of states found"),
                 QStringLiteral("the import reads controllers in the template's shape"));
            return false;
        }
        return true;
    }

    bool readFunction()
    {
        static const QRegularExpression fn(QStringLiteral("KobukiNavigationStatechart\\s*\\("));
        const auto m = fn.match(m_src);
        if (!m.hasMatch()) {
            fail(0, QStringLiteral("no KobukiNavigationStatechart function found"),
                 QStringLiteral("the file must define the course's controller function"));
            return false;
        }
        Parser p(m_src);
        const int open = m_src.indexOf(QLatin1Char('{'), m.capturedEnd());
        if (open < 0) {
            fail(lineOf(m.capturedStart()), QStringLiteral("the function has no body"), QString());
            return false;
        }
        p.setPos(open);
        auto body = p.statement();
        if (!body || body->kind != Stmt::Block) {
            fail(lineOf(open), QStringLiteral("could not parse the function body"),
                 QStringLiteral("check that braces and parentheses balance"));
            return false;
        }
        bool sawTransitions = false, sawActions = false;
        for (auto &s : body->body) {
            if (s->kind == Stmt::Simple && readDeclaration(*s))
                continue;
            if (s->kind == Stmt::If && !sawTransitions && s->text.contains(QLatin1String("state"))) {
                if (m_stateVar.isEmpty()) {
                    fail(s->line, QStringLiteral("transitions before a static state variable"), QString());
                    return false;
                }
                sawTransitions = true;
                readChain(*s);
                continue;
            }
            if (s->kind == Stmt::Switch && s->text == m_stateVar && !sawActions) {
                sawActions = true;
                ensureNodes();
                readActions(*s);
                continue;
            }
            if (s->kind == Stmt::Simple && isBoilerplate(s->text))
                continue;
            unmapped(s->line, QStringLiteral("statement `%1` is outside the template's sections")
                                  .arg(s->text.left(60)));
        }
        if (m_stateVar.isEmpty()) {
            fail(lineOf(open), QStringLiteral("no function-static variable of type %1 holds the state")
                                   .arg(m_stateEnum),
                 QStringLiteral("declare `static %1 state = INITIAL;`").arg(m_stateEnum));
            return false;
        }
        ensureNodes();
        return true;
    }

    bool isBoilerplate(const QString &t) const
    {
        static const QRegularExpression voidCast(QStringLiteral("^\\(void\\)\\s*\\w+$"));
        static const QRegularExpression out(QStringLiteral("^\\*\\s*p(Left|Right)WheelSpeed\\s*=\\s*(left|right)WheelSpeed$"));
        return voidCast.match(t).hasMatch() || out.match(t).hasMatch();
    }

    bool readDeclaration(const Stmt &s)
    {
        static const QRegularExpression decl(
            QStringLiteral("^(static\\s+)?((?:const\\s+)?[A-Za-z_]\\w*(?:\\s*\\*)?)\\s+([A-Za-z_]\\w*)\\s*(?:=\\s*(.+))?$"));
        const auto m = decl.match(s.text);
        if (!m.hasMatch() || m.captured(2) == QLatin1String("return"))
            return false;
        const bool isStatic = !m.captured(1).isEmpty();
        const QString type = m.captured(2).simplified();
        const QString name = m.captured(3);
        const QString init = m.captured(4).trimmed();
        if (!isStatic) {
            if ((name == QLatin1String("leftWheelSpeed") || name == QLatin1String("rightWheelSpeed")) &&
                (init.isEmpty() || init == QLatin1String("0")))
                return true;
            unmapped(s.line, QStringLiteral("local variable `%1` (charts keep only function-static "
                                            "variables; make it a chart variable)").arg(name));
            return true;
        }
        if (type == m_stateEnum) {
            if (m_stateVar.isEmpty()) {
                m_stateVar = name;
                m_initialState = init;
            } else {
                m_historyVars.insert(name, init);
            }
            return true;
        }
        Variable v;
        v.id = m_r.chart.nextId(QStringLiteral("V"));
        v.name = name;
        v.type = type;
        v.initial = init;
        m_r.chart.variables.push_back(v);
        return true;
    }

    // Creates the state nodes once the superstate (if any) is known.
    void ensureNodes()
    {
        if (m_nodesMade)
            return;
        m_nodesMade = true;
        Chart &c = m_r.chart;
        Node init;
        init.id = c.nextId(QStringLiteral("I"));
        init.kind = NodeKind::Initial;
        c.nodes.push_back(init);
        m_rootInitial = init.id;
        for (const auto &s : m_states) {
            if (m_members.contains(s) && m_compositeId.isEmpty())
                makeComposite();
            Node n;
            n.id = c.nextId(QStringLiteral("S"));
            n.name = s;
            n.parent = m_members.contains(s) ? m_compositeId : QString();
            c.nodes.push_back(n);
            m_ids.insert(s, n.id);
        }
        const QString first = m_ids.value(m_initialState.isEmpty() ? m_states.first() : m_initialState);
        addTransition(m_rootInitial, first.isEmpty() ? m_ids.value(m_states.first()) : first);
        if (!m_compositeId.isEmpty()) {
            const QString def = m_ids.value(m_historyDefault);
            addTransition(m_compositeInitial, def);
            if (!m_historyNode.isEmpty())
                addTransition(m_historyNode, def);
        }
    }

    void makeComposite()
    {
        Chart &c = m_r.chart;
        Node comp;
        comp.id = c.nextId(QStringLiteral("S"));
        comp.name = QStringLiteral("RUNNING");
        while (m_states.contains(comp.name))
            comp.name += QLatin1Char('_');
        comp.comment = QStringLiteral("the running region: B0 pauses it, the history resumes it");
        c.nodes.push_back(comp);
        m_compositeId = comp.id;
        Node init;
        init.id = c.nextId(QStringLiteral("I"));
        init.kind = NodeKind::Initial;
        init.parent = comp.id;
        c.nodes.push_back(init);
        m_compositeInitial = init.id;
        if (!m_historyName.isEmpty()) {
            Node h;
            h.id = c.nextId(QStringLiteral("H"));
            h.kind = NodeKind::History;
            h.name = m_historyName;
            h.parent = comp.id;
            c.nodes.push_back(h);
            m_historyNode = h.id;
        }
    }

    QString addTransition(const QString &src, const QString &dst, const QString &guard = QString(),
                          const QString &action = QString())
    {
        Transition t;
        t.id = m_r.chart.nextId(QStringLiteral("T"));
        t.source = src;
        t.target = dst;
        t.guard = guard;
        t.action = action;
        t.priority = 1000 + int(m_r.chart.transitions.size());
        m_r.chart.transitions.push_back(t);
        return t.id;
    }

    // Walks an if / else-if chain: onBranch for each `if`, onElse for a final plain `else`.
    template <class Branch, class Else>
    static void walkChain(const Stmt &top, Branch onBranch, Else onElse)
    {
        for (const Stmt *cur = &top; cur;) {
            onBranch(*cur);
            if (cur->body.size() < 2)
                break;
            const Stmt *els = cur->body[1].get();
            if (els->kind != Stmt::If) {
                onElse(*els);
                break;
            }
            cur = els;
        }
    }

    // Flattens a block (or single statement) into its statements.
    static std::vector<const Stmt *> flat(const Stmt &s)
    {
        std::vector<const Stmt *> out;
        if (s.kind == Stmt::Block)
            for (const auto &c : s.body)
                out.push_back(c.get());
        else
            out.push_back(&s);
        return out;
    }

    // `state = X` -> target node id (a state or the history); empty when not a state assignment.
    QString assignedTarget(const Stmt &s) const
    {
        static const QRegularExpression re(QStringLiteral("^(\\w+)\\s*=\\s*(\\w+)$"));
        const auto m = re.match(s.text);
        if (s.kind != Stmt::Simple || !m.hasMatch() || m.captured(1) != m_stateVar)
            return {};
        if (m_ids.contains(m.captured(2)))
            return m_ids.value(m.captured(2));
        if (m.captured(2) == m_historyName && !m_historyNode.isEmpty())
            return m_historyNode;
        return QStringLiteral("?");
    }

    // A transition body: the state assignment is the target, everything else the action.
    bool readBody(const QString &src, const std::vector<const Stmt *> &stmts, const QString &guard,
                  int line)
    {
        QString target;
        QStringList action;
        for (const Stmt *s : stmts) {
            if (s->kind == Stmt::Break)
                continue;
            const QString t = assignedTarget(*s);
            if (t == QStringLiteral("?")) {
                unmapped(s->line, QStringLiteral("`%1` assigns something that is not a state").arg(s->text));
            } else if (!t.isEmpty()) {
                target = t;
            } else {
                action << statementText(*s);
            }
        }
        if (target.isEmpty()) {
            if (!action.isEmpty())
                unmapped(line, QStringLiteral("code without a state change in the transition "
                                              "section (`%1`); move it into a state action")
                                   .arg(action.join(QLatin1Char(' ')).left(60)));
            return false;
        }
        addTransition(src, target, guard, action.join(QLatin1Char('\n')));
        return true;
    }

    // The transitions of one state: an if/else-if chain or plain statements.
    void readStateBody(const QString &src, const std::vector<const Stmt *> &stmts, int line)
    {
        std::vector<const Stmt *> loose;
        for (const Stmt *s : stmts) {
            if (s->kind == Stmt::If) {
                walkChain(
                    *s, [&](const Stmt &b) { readBody(src, flat(*b.body[0]), b.text, b.line); },
                    [&](const Stmt &els) { readBody(src, flat(els), QString(), els.line); });
            } else if (s->kind != Stmt::Break) {
                loose.push_back(s);
            }
        }
        if (!loose.empty())
            readBody(src, loose, QString(), line);
    }

    void splitCondition(const QString &cond, QStringList &states, QStringList &others) const
    {
        static const QRegularExpression stateEq(QStringLiteral("^\\(?\\s*(\\w+)\\s*==\\s*(\\w+)\\s*\\)?$"));
        for (const QString &term : splitTop(cond, QStringLiteral("||"))) {
            const auto m = stateEq.match(term);
            if (m.hasMatch() && m.captured(1) == m_stateVar && m_states.contains(m.captured(2)))
                states << m.captured(2);
            else
                others << term;
        }
    }

    void readChain(const Stmt &top)
    {
        // Pass 1: a pause region decides which states form the running superstate.
        bool found = false;
        walkChain(
            top,
            [&](const Stmt &b) {
                QStringList states, others;
                splitCondition(b.text, states, others);
                const auto body = flat(*b.body[0]);
                if (!found && !states.isEmpty() && !others.isEmpty() && body.size() == 1 &&
                    body[0]->kind == Stmt::Switch && body[0]->text == m_stateVar) {
                    preparePauseRegion(states, *body[0]);
                    found = true;
                }
            },
            [](const Stmt &) {});
        ensureNodes();
        walkChain(
            top,
            [&](const Stmt &b) {
                QStringList states, others;
                splitCondition(b.text, states, others);
                const auto body = flat(*b.body[0]);
                if (!states.isEmpty() && others.isEmpty()) {
                    for (const auto &st : states)
                        readStateBody(m_ids.value(st), body, b.line);
                } else if (!states.isEmpty() && body.size() == 1 && body[0]->kind == Stmt::Switch &&
                           body[0]->text == m_stateVar) {
                    readPauseRegion(states, others.join(QStringLiteral(" || ")), *body[0]);
                } else {
                    unmapped(b.line, QStringLiteral("transition branch `if (%1)` is not `%2 == STATE`")
                                         .arg(b.text.left(60), m_stateVar));
                }
            },
            [&](const Stmt &els) {
                unmapped(els.line, QStringLiteral("a final `else` in the transition section"));
            });
    }

    // Groups of a switch: labels then statements up to break.
    struct CaseGroup {
        QStringList labels;
        bool isDefault = false;
        std::vector<const Stmt *> stmts;
        int line = 0;
    };
    static QVector<CaseGroup> groups(const Stmt &sw)
    {
        QVector<CaseGroup> out;
        bool open = false;
        for (const auto &s : sw.body) {
            if (s->kind == Stmt::Case || s->kind == Stmt::Default) {
                if (!open || !out.last().stmts.empty()) {
                    out.push_back({});
                    out.last().line = s->line;
                }
                open = true;
                if (s->kind == Stmt::Case)
                    out.last().labels << s->text;
                else
                    out.last().isDefault = true;
            } else if (s->kind == Stmt::Break) {
                open = false;
            } else if (!out.isEmpty()) {
                out.last().stmts.push_back(s.get());
            }
        }
        return out;
    }

    void preparePauseRegion(const QStringList &pauseStates, const Stmt &sw)
    {
        const auto gs = groups(sw);
        // The default case is the running region: it saves the history and goes to a pause state.
        for (const auto &g : gs) {
            if (!g.isDefault)
                continue;
            static const QRegularExpression save(QStringLiteral("^(\\w+)\\s*=\\s*(\\w+)$"));
            for (const Stmt *s : g.stmts) {
                const auto m = save.match(s->text);
                if (m.hasMatch() && m.captured(2) == m_stateVar && m_historyVars.contains(m.captured(1)))
                    m_historyName = m.captured(1);
            }
        }
        for (const auto &s : m_states)
            if (!pauseStates.contains(s))
                m_members.insert(s);
        m_historyDefault = m_historyVars.value(m_historyName);
        if (!m_states.contains(m_historyDefault))
            for (const auto &s : m_states)
                if (m_members.contains(s)) {
                    m_historyDefault = s;
                    break;
                }
    }

    void readPauseRegion(const QStringList &pauseStates, const QString &pauseGuard, const Stmt &sw)
    {
        Q_UNUSED(pauseStates);
        const auto gs = groups(sw);
        for (const auto &g : gs) {
            if (g.isDefault) {
                std::vector<const Stmt *> rest;
                static const QRegularExpression save(QStringLiteral("^(\\w+)\\s*=\\s*(\\w+)$"));
                for (const Stmt *s : g.stmts) {
                    const auto m = save.match(s->text);
                    if (m.hasMatch() && m.captured(1) == m_historyName && m.captured(2) == m_stateVar)
                        continue;
                    rest.push_back(s);
                }
                readBody(m_compositeId, rest, pauseGuard, g.line);
                continue;
            }
            for (const auto &l : g.labels) {
                if (!m_ids.contains(l)) {
                    unmapped(g.line, QStringLiteral("case `%1` is not a state").arg(l));
                    continue;
                }
                readStateBody(m_ids.value(l), g.stmts, g.line);
            }
        }
    }

    void readActions(const Stmt &sw)
    {
        static const QRegularExpression zero(
            QStringLiteral("^(left|right)WheelSpeed\\s*=\\s*0$"));
        for (const auto &g : groups(sw)) {
            QStringList text;
            bool allZero = true;
            for (const Stmt *s : g.stmts) {
                text << statementText(*s);
                allZero = allZero && zero.match(s->text).hasMatch();
            }
            if (g.isDefault) {
                if (!allZero)
                    unmapped(g.line, QStringLiteral("the default state action (`%1`) applies to no "
                                                    "particular state; copy it into the states "
                                                    "that need it")
                                         .arg(text.join(QLatin1Char(' ')).left(60)));
                continue;
            }
            for (const auto &l : g.labels) {
                Node *n = m_r.chart.node(m_ids.value(l));
                if (!n) {
                    unmapped(g.line, QStringLiteral("case `%1` is not a state").arg(l));
                    continue;
                }
                n->during = text.join(QLatin1Char('\n'));
            }
        }
    }

    QString m_raw, m_file, m_src;
    ImportResult m_r;
    QMap<QString, QStringList> m_enums;
    QString m_stateEnum, m_stateVar, m_initialState;
    QStringList m_states;
    QMap<QString, QString> m_historyVars; // name -> initial value
    QMap<QString, QString> m_ids;         // state name -> node id
    QSet<QString> m_members;              // states inside the running superstate
    QString m_compositeId, m_compositeInitial, m_historyNode, m_historyName, m_historyDefault;
    QString m_rootInitial;
    bool m_nodesMade = false;
};

} // namespace

ImportResult importTemplateC(const QString &source, const QString &fileName)
{
    Importer im(source, fileName);
    return im.run();
}

} // namespace ks::codegen
