// chart_editor.cpp - the chart editor widget: tools, palette, view, property panel, findings, generated C.
#include "chart_editor.h"

#include "chart_autolayout.h"
#include "chart_scene.h"

#include "ks/editor/chart_file.h"
#include "ks/editor/chart_layout.h"
#include "ks/editor/chart_validation.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QClipboard>
#include <QDragEnterEvent>
#include <QFileInfo>
#include <QFormLayout>
#include <QGraphicsView>
#include <QHeaderView>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QMimeData>
#include <QPainter>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QSplitter>
#include <QStackedWidget>
#include <QSvgGenerator>
#include <QTableWidget>
#include <QTextBlock>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>
#include <QWheelEvent>

namespace ks::editor {
namespace {

const char *kToolMime = "application/x-ks-chart-tool";
const char *kFragmentMime = "application/x-ks-chart-fragment";

/** Commits a QPlainTextEdit when it loses focus. */
class FocusOutFilter : public QObject {
public:
    FocusOutFilter(QObject *parent, std::function<void()> fn) : QObject(parent), m_fn(std::move(fn)) {}
    bool eventFilter(QObject *o, QEvent *e) override
    {
        if (e->type() == QEvent::FocusOut)
            m_fn();
        return QObject::eventFilter(o, e);
    }

private:
    std::function<void()> m_fn;
};

/** Renders a scene's chart into a painter target. */
void renderChart(ChartScene *scene, QPainter *p, const QRectF &target)
{
    scene->setShowGrid(false);
    const QStringList sel = scene->selectedIds();
    scene->setSelectedIds({});
    scene->render(p, target, scene->chartBounds());
    scene->setSelectedIds(sel);
    scene->setShowGrid(true);
}

bool exportScene(ChartScene *scene, const QString &path, const QString &title, QString *error)
{
    const QRectF b = scene->chartBounds();
    if (path.endsWith(QLatin1String(".svg"), Qt::CaseInsensitive)) {
        QSvgGenerator gen;
        gen.setFileName(path);
        gen.setSize(b.size().toSize());
        gen.setViewBox(QRectF(QPointF(0, 0), b.size()));
        gen.setTitle(title);
        gen.setDescription(QStringLiteral("Statechart exported by Kobuki Studio"));
        QPainter p;
        if (!p.begin(&gen)) {
            if (error)
                *error = QStringLiteral("%1: cannot write the SVG file").arg(path);
            return false;
        }
        renderChart(scene, &p, QRectF(QPointF(0, 0), b.size()));
        p.end();
        return true;
    }
    if (!path.endsWith(QLatin1String(".png"), Qt::CaseInsensitive)) {
        if (error)
            *error = QStringLiteral("%1: export as .png or .svg").arg(path);
        return false;
    }
    const double scale = 2.0; // crisp in reports
    QImage img((b.size() * scale).toSize(), QImage::Format_ARGB32);
    img.fill(Qt::white);
    QPainter p(&img);
    renderChart(scene, &p, QRectF(QPointF(0, 0), b.size() * scale));
    p.end();
    if (!img.save(path)) {
        if (error)
            *error = QStringLiteral("%1: cannot write the PNG file").arg(path);
        return false;
    }
    return true;
}

} // namespace

/**
 * The view: Ctrl+wheel zooms; palette items can be dropped onto it. Until the student zooms, the
 * chart is fitted again whenever the view changes size (it opens fitted once it is shown).
 */
class ChartView : public QGraphicsView {
public:
    bool fitting = true;   ///< false once the student zoomed by hand; Fit sets it again
    std::function<void()> refit;
    ChartView(ChartScene *s, QWidget *parent) : QGraphicsView(s, parent), m_scene(s)
    {
        setAcceptDrops(true);
        setRenderHint(QPainter::Antialiasing);
        setTransformationAnchor(QGraphicsView::AnchorUnderMouse);
        setDragMode(QGraphicsView::NoDrag);
    }

protected:
    void wheelEvent(QWheelEvent *e) override
    {
        if (e->modifiers() & Qt::ControlModifier) {
            const double f = e->angleDelta().y() > 0 ? 1.15 : 1 / 1.15;
            fitting = false;
            scale(f, f);
            return;
        }
        QGraphicsView::wheelEvent(e);
    }
    void resizeEvent(QResizeEvent *e) override
    {
        QGraphicsView::resizeEvent(e);
        if (fitting && refit)
            refit();
    }
    void dragEnterEvent(QDragEnterEvent *e) override
    {
        if (e->mimeData()->hasFormat(QString::fromLatin1(kToolMime)))
            e->acceptProposedAction();
    }
    void dragMoveEvent(QDragMoveEvent *e) override
    {
        if (e->mimeData()->hasFormat(QString::fromLatin1(kToolMime)))
            e->acceptProposedAction();
    }
    void dropEvent(QDropEvent *e) override
    {
        const QString kind = QString::fromLatin1(e->mimeData()->data(QString::fromLatin1(kToolMime)));
        const QPointF p = mapToScene(e->position().toPoint());
        ChartDocument *doc = m_scene->document();
        const QString parent = m_scene->nodeAt(p);
        const Node *pn = doc->chart().node(parent);
        const QString container = pn && pn->kind == NodeKind::State ? parent : QString();
        QString id;
        if (kind == QLatin1String("state"))
            id = doc->addState(QStringLiteral("STATE"), container,
                               QRectF(snapToGrid(p.x() - kStateWidth / 2), snapToGrid(p.y() - kStateHeight / 2),
                                      kStateWidth, kStateHeight));
        else
            id = doc->addPseudoState(kind == QLatin1String("history") ? NodeKind::History : NodeKind::Initial,
                                     container, QPointF(snapToGrid(p.x()), snapToGrid(p.y())));
        if (!id.isEmpty())
            m_scene->setSelectedIds({id});
        e->acceptProposedAction();
    }

private:
    ChartScene *m_scene;
};

/** Palette list whose entries can be dragged onto the diagram. */
class PaletteList : public QListWidget {
public:
    explicit PaletteList(QWidget *parent) : QListWidget(parent)
    {
        setDragEnabled(true);
        setDragDropMode(QAbstractItemView::DragOnly);
    }

protected:
    QMimeData *mimeData(const QList<QListWidgetItem *> &items) const override
    {
        auto *m = new QMimeData;
        if (!items.isEmpty())
            m->setData(QString::fromLatin1(kToolMime), items.first()->data(Qt::UserRole).toByteArray());
        return m;
    }
};

ChartEditor::ChartEditor(QWidget *parent)
    : QWidget(parent), m_doc(new ChartDocument(this)), m_scene(new ChartScene(m_doc, this))
{
    buildUi();
    connect(m_doc, &ChartDocument::semanticsChanged, this, &ChartEditor::onSemanticsChanged);
    connect(m_doc, &ChartDocument::changed, this, &ChartEditor::refreshProperties);
    connect(m_scene, &ChartScene::selectionChangedIds, this, &ChartEditor::onSelection);
    connect(m_scene, &ChartScene::renameRequested, this, &ChartEditor::startRename);
    connect(m_doc->undoStack(), &QUndoStack::cleanChanged, this,
            [this](bool clean) { emit modificationChanged(!clean); });
    newChart();
}

void ChartEditor::newChart()
{
    m_doc->reset(Chart{}, Layout{});
    const QString init = m_doc->addPseudoState(NodeKind::Initial, QString(), {40, 60});
    const QString first = m_doc->addState(QStringLiteral("PAUSE_WAIT_PRESS"), QString(), {110, 40, 220, 60});
    m_doc->addTransition(init, first);
    m_doc->reset(m_doc->chart(), m_doc->layout());
    m_compileDiagnostics.clear();
}

ChartEditor::~ChartEditor() = default;

QGraphicsView *ChartEditor::view() const
{
    return m_view;
}

QStringList ChartEditor::selectedIds() const
{
    return m_scene->selectedIds();
}

void ChartEditor::buildUi()
{
    auto *top = new QVBoxLayout(this);
    top->setContentsMargins(0, 0, 0, 0);
    auto *bar = new QToolBar(this);
    top->addWidget(bar);
    m_tools = new QActionGroup(this);
    auto tool = [&](const QString &text, ChartTool t, const QString &tip, const QKeySequence &key) {
        QAction *a = bar->addAction(text);
        a->setCheckable(true);
        a->setToolTip(tip);
        a->setShortcut(key);
        a->setData(int(t));
        m_tools->addAction(a);
        connect(a, &QAction::triggered, this, [this, t] { m_scene->setTool(t); });
        return a;
    };
    tool(tr("Select"), ChartTool::Select, tr("Select and move (drag on empty space selects a box)"),
         QKeySequence(Qt::Key_Escape))->setChecked(true);
    tool(tr("State"), ChartTool::AddState, tr("Click or drag a rectangle to add a state"), QKeySequence(Qt::Key_S));
    tool(tr("Initial"), ChartTool::AddInitial, tr("Add the initial pseudo-state of a state or the chart"),
         QKeySequence(Qt::Key_I));
    tool(tr("History"), ChartTool::AddHistory, tr("Add a shallow history inside a superstate"),
         QKeySequence(Qt::Key_H));
    tool(tr("Connect"), ChartTool::Connect, tr("Drag from a state to another to add a transition (or Alt+drag)"),
         QKeySequence(Qt::Key_T));
    bar->addSeparator();
    QAction *undo = m_undoAction = m_doc->undoStack()->createUndoAction(this, tr("Undo"));
    undo->setShortcut(QKeySequence::Undo);
    undo->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    QAction *redo = m_redoAction = m_doc->undoStack()->createRedoAction(this, tr("Redo"));
    redo->setShortcut(QKeySequence::Redo);
    redo->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    bar->addAction(undo);
    bar->addAction(redo);
    // Widget-with-children shortcuts are relative to the widgets holding the action: the editor
    // holds them too, so they work wherever the focus is inside it (not only on the tool bar).
    addAction(undo);
    addAction(redo);
    auto action = [&](const QString &text, const QKeySequence &key, auto fn) {
        QAction *a = bar->addAction(text);
        addAction(a);
        a->setShortcut(key);
        a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
        connect(a, &QAction::triggered, this, fn);
        return a;
    };
    action(tr("Rename"), QKeySequence(Qt::Key_F2), [this] {
        if (selectedIds().size() == 1)
            startRename(selectedIds().first());
    });
    action(tr("Delete"), QKeySequence::Delete, [this] { deleteSelection(); });
    action(tr("Copy"), QKeySequence::Copy, [this] { copySelection(); });
    action(tr("Paste"), QKeySequence::Paste, [this] { paste(); });
    bar->addSeparator();
    action(tr("Auto layout"), QKeySequence(Qt::CTRL | Qt::Key_L), [this] { autoLayout(); })
        ->setToolTip(tr("Lay the whole chart out automatically with Graphviz dot (undoable; your own layout "
                        "is kept until you ask)"));
    action(tr("Zoom +"), QKeySequence::ZoomIn, [this] { zoomBy(1.25); });
    action(tr("Zoom -"), QKeySequence::ZoomOut, [this] { zoomBy(0.8); });
    action(tr("Fit"), QKeySequence(Qt::CTRL | Qt::Key_0), [this] { zoomToFit(); });
    bar->addSeparator();
    action(tr("Check C"), QKeySequence(Qt::CTRL | Qt::Key_B), [this] { checkCompiles(); })
        ->setToolTip(tr("Compile the generated C and mark guards and actions with errors"));
    m_panelsAction = new QAction(tr("Panels"), this);
    bar->insertAction(bar->actions().value(0), m_panelsAction);   // first: it must not drop into the overflow
    m_panelsAction->setCheckable(true);
    m_panelsAction->setChecked(true);
    m_panelsAction->setToolTip(tr("Show the palette, the properties and the generated C beside the diagram"));
    connect(m_panelsAction, &QAction::toggled, this, [this](bool on) { showPanels(on); });
    // A click on Panels is the student's choice: from then on the width no longer decides.
    connect(m_panelsAction, &QAction::triggered, this, [this] { m_panelsAuto = false; });

    auto *split = new QSplitter(Qt::Horizontal, this);
    top->addWidget(split, 1);

    auto *palette = new PaletteList(split);
    palette->setObjectName(QStringLiteral("chartPalette"));
    for (const auto &[text, kind] : {std::pair{tr("State"), "state"}, std::pair{tr("Initial state"), "initial"},
                                     std::pair{tr("History (H)"), "history"}}) {
        auto *it = new QListWidgetItem(text, palette);
        it->setData(Qt::UserRole, QByteArray(kind));
        it->setToolTip(tr("Drag onto the diagram"));
    }
    palette->setMaximumWidth(130);
    split->addWidget(palette);
    m_palette = palette;

    auto *centre = new QSplitter(Qt::Vertical, split);
    m_view = new ChartView(m_scene, centre);
    m_view->refit = [this] { fitView(); };
    m_view->setContextMenuPolicy(Qt::CustomContextMenu);
    connect(m_view, &QWidget::customContextMenuRequested, this, [this](const QPoint &pos) {
        const QString id = m_scene->elementAt(m_view->mapToScene(pos));
        const Chart &c = m_doc->chart();
        const Node *n = c.node(id);
        if (id.isEmpty() || (n && n->kind != NodeKind::State))
            return;
        QMenu menu(this);
        const bool on = m_scene->breakpointMarks().contains(id);
        const QString what = n ? tr("entering %1").arg(n->name) : tr("this transition");
        menu.addAction(on ? tr("Remove breakpoint on %1").arg(what) : tr("Break on %1").arg(what), this,
                       [this, id] { emit breakpointToggleRequested(id); });
        menu.exec(m_view->viewport()->mapToGlobal(pos));
    });
    m_view->setObjectName(QStringLiteral("chartView"));
    centre->addWidget(m_view);
    m_diagList = new QListWidget(centre);
    m_diagList->setObjectName(QStringLiteral("chartFindings"));
    centre->addWidget(m_diagList);
    centre->setStretchFactor(0, 4);
    centre->setStretchFactor(1, 1);
    centre->setSizes({1000, 90});   // the findings are marked on the diagram too; the list stays short
    connect(m_diagList, &QListWidget::itemActivated, this,
            [this](QListWidgetItem *it) { selectElement(it->data(Qt::UserRole).toString()); });
    connect(m_diagList, &QListWidget::itemClicked, this,
            [this](QListWidgetItem *it) { selectElement(it->data(Qt::UserRole).toString()); });
    split->addWidget(centre);

    auto *right = new QSplitter(Qt::Vertical, split);
    // The property pages scroll: the tallest page must not raise the window's minimum height
    // beyond a laptop screen (it did to 964 px).
    auto *propsScroll = new QScrollArea(right);
    propsScroll->setWidgetResizable(true);
    propsScroll->setFrameShape(QFrame::NoFrame);
    m_props = new QStackedWidget(propsScroll);
    propsScroll->setWidget(m_props);
    right->addWidget(propsScroll);
    m_codeView = new QPlainTextEdit(right);
    m_codeView->setObjectName(QStringLiteral("generatedC"));
    m_codeView->setReadOnly(true);
    m_codeView->setLineWrapMode(QPlainTextEdit::NoWrap);
    m_codeView->setFont(QFont(QStringLiteral("monospace"), 9));
    right->addWidget(m_codeView);
    split->addWidget(right);
    m_side = right;
    split->setStretchFactor(1, 3);
    split->setStretchFactor(2, 2);
    split->setSizes({100, 900, 340});   // the diagram gets the room (the active state is shown there while debugging)
    right->setSizes({300, 400});
    connect(m_codeView, &QPlainTextEdit::cursorPositionChanged, this, [this] {
        if (!m_refreshing && m_codeView->hasFocus())
            selectElementAtGeneratedLine(m_codeView->textCursor().blockNumber() + 1);
    });

    auto plain = [&](QWidget *parent, auto commit) {
        auto *e = new QPlainTextEdit(parent);
        e->setFont(QFont(QStringLiteral("monospace"), 9));
        e->setTabChangesFocus(true);
        e->setMaximumHeight(90);
        e->installEventFilter(new FocusOutFilter(e, commit));
        return e;
    };
    // Page 0: the chart (nothing or several things selected).
    auto *chartPage = new QWidget(m_props);
    auto *cf = new QFormLayout(chartPage);
    m_chartName = new QLineEdit(chartPage);
    connect(m_chartName, &QLineEdit::editingFinished, this, [this] {
        if (!m_refreshing && m_chartName->text() != m_doc->chart().name)
            m_doc->setChartName(m_chartName->text());
    });
    cf->addRow(tr("Chart"), m_chartName);
    m_chartComment = plain(chartPage, [this] {
        if (!m_refreshing && m_chartComment->toPlainText() != m_doc->chart().comment)
            m_doc->setChartComment(m_chartComment->toPlainText());
    });
    cf->addRow(tr("Comment"), m_chartComment);
    m_vars = new QTableWidget(0, 4, chartPage);
    m_vars->setObjectName(QStringLiteral("chartVariables"));
    m_vars->setHorizontalHeaderLabels({tr("Name"), tr("C type"), tr("Initial / value"), tr("Constant")});
    m_vars->horizontalHeader()->setStretchLastSection(true);
    connect(m_vars, &QTableWidget::itemChanged, this, [this] {
        if (m_refreshing)
            return;
        QVector<Variable> vars;
        for (int r = 0; r < m_vars->rowCount(); ++r) {
            auto text = [&](int c) { return m_vars->item(r, c) ? m_vars->item(r, c)->text().trimmed() : QString(); };
            if (text(0).isEmpty())
                continue;
            Variable v;
            v.id = m_vars->item(r, 0)->data(Qt::UserRole).toString();
            v.name = text(0);
            v.type = text(1);
            v.initial = text(2);
            v.isConstant = m_vars->item(r, 3) && m_vars->item(r, 3)->checkState() == Qt::Checked;
            if (const Variable *old = m_doc->chart().variable(v.id))
                v.comment = old->comment;
            vars << v;
        }
        if (vars != m_doc->chart().variables)
            m_doc->setVariables(vars);
    });
    cf->addRow(tr("Variables"), m_vars);
    auto *addVar = new QPushButton(tr("Add variable"), chartPage);
    connect(addVar, &QPushButton::clicked, this, [this] {
        QVector<Variable> vars = m_doc->chart().variables;
        QString name = QStringLiteral("value");
        for (int i = 2; std::any_of(vars.begin(), vars.end(), [&](const Variable &v) { return v.name == name; }); ++i)
            name = QStringLiteral("value%1").arg(i);
        vars << Variable{QString(), name, QStringLiteral("int32_t"), QStringLiteral("0"), false, QString()};
        m_doc->setVariables(vars);
    });
    cf->addRow(QString(), addVar);
    m_props->addWidget(chartPage);

    // Page 1: a state.
    auto *statePage = new QWidget(m_props);
    auto *sf = new QFormLayout(statePage);
    m_stateName = new QLineEdit(statePage);
    m_stateName->setObjectName(QStringLiteral("stateName"));
    connect(m_stateName, &QLineEdit::editingFinished, this, [this] {
        const auto sel = selectedIds();
        if (m_refreshing || sel.size() != 1)
            return;
        const Node *n = m_doc->chart().node(sel.first());
        if (n && n->name != m_stateName->text()) {
            QString err;
            if (!m_doc->setField(n->id, ChartField::Name, m_stateName->text(), &err))
                m_stateName->setToolTip(err);
        }
    });
    sf->addRow(tr("Name"), m_stateName);
    auto stateField = [this](ChartField f, QPlainTextEdit **slot) {
        return [this, f, slot] {
            const auto sel = selectedIds();
            if (m_refreshing || sel.size() != 1 || !m_doc->chart().node(sel.first()))
                return;
            const Node *n = m_doc->chart().node(sel.first());
            const QString cur = f == ChartField::Entry ? n->entry : f == ChartField::During ? n->during
                              : f == ChartField::Exit  ? n->exit : n->comment;
            if ((*slot)->toPlainText() != cur)
                m_doc->setField(n->id, f, (*slot)->toPlainText());
        };
    };
    m_entry = plain(statePage, stateField(ChartField::Entry, &m_entry));
    m_during = plain(statePage, stateField(ChartField::During, &m_during));
    m_exit = plain(statePage, stateField(ChartField::Exit, &m_exit));
    m_stateComment = plain(statePage, stateField(ChartField::Comment, &m_stateComment));
    sf->addRow(tr("Entry"), m_entry);
    sf->addRow(tr("During"), m_during);
    sf->addRow(tr("Exit"), m_exit);
    sf->addRow(tr("Comment"), m_stateComment);
    sf->addRow(new QLabel(tr("C statements. Outputs: leftWheelSpeed, rightWheelSpeed (mm/s).\n"
                             "Inputs: sensors, netDistance, netAngle, accelAxes, isSimulator,\n"
                             "chart variables, timeInState_ms."),
                          statePage));
    m_props->addWidget(statePage);

    // Page 2: a transition.
    auto *transPage = new QWidget(m_props);
    auto *tf = new QFormLayout(transPage);
    m_guard = new QLineEdit(transPage);
    m_guard->setObjectName(QStringLiteral("transitionGuard"));
    m_guard->setFont(QFont(QStringLiteral("monospace"), 9));
    connect(m_guard, &QLineEdit::editingFinished, this, [this] {
        const auto sel = selectedIds();
        const Transition *t = sel.size() == 1 ? m_doc->chart().transition(sel.first()) : nullptr;
        if (!m_refreshing && t && t->guard != m_guard->text())
            m_doc->setField(t->id, ChartField::Guard, m_guard->text());
    });
    tf->addRow(tr("Guard [C]"), m_guard);
    m_after = new QSpinBox(transPage);
    m_after->setRange(0, 3600000);
    m_after->setSingleStep(80);
    m_after->setSuffix(tr(" ms"));
    m_after->setSpecialValueText(tr("none"));
    connect(m_after, &QSpinBox::editingFinished, this, [this] {
        const auto sel = selectedIds();
        const Transition *t = sel.size() == 1 ? m_doc->chart().transition(sel.first()) : nullptr;
        if (!m_refreshing && t && t->after_ms != m_after->value())
            m_doc->setAfter(t->id, m_after->value());
    });
    tf->addRow(tr("after()"), m_after);
    m_priority = new QSpinBox(transPage);
    m_priority->setRange(1, 99);
    connect(m_priority, &QSpinBox::editingFinished, this, [this] {
        const auto sel = selectedIds();
        const Transition *t = sel.size() == 1 ? m_doc->chart().transition(sel.first()) : nullptr;
        if (!m_refreshing && t && t->priority != m_priority->value())
            m_doc->setPriority(t->id, m_priority->value());
    });
    tf->addRow(tr("Priority"), m_priority);
    auto transField = [this](ChartField f, QPlainTextEdit **slot) {
        return [this, f, slot] {
            const auto sel = selectedIds();
            const Transition *t = sel.size() == 1 ? m_doc->chart().transition(sel.first()) : nullptr;
            if (m_refreshing || !t)
                return;
            if ((*slot)->toPlainText() != (f == ChartField::Action ? t->action : t->comment))
                m_doc->setField(t->id, f, (*slot)->toPlainText());
        };
    };
    m_action = plain(transPage, transField(ChartField::Action, &m_action));
    m_transComment = plain(transPage, transField(ChartField::Comment, &m_transComment));
    tf->addRow(tr("Action"), m_action);
    tf->addRow(tr("Comment"), m_transComment);
    m_props->addWidget(transPage);

    m_rename = new QLineEdit(m_view->viewport());
    m_rename->setObjectName(QStringLiteral("inlineRename"));
    m_rename->hide();
    connect(m_rename, &QLineEdit::editingFinished, this, &ChartEditor::commitRename);
    onSemanticsChanged();
}

bool ChartEditor::load(const QString &path, QString *error)
{
    return apply(loadChartFile(path), path, error);
}

bool ChartEditor::loadBytes(const QByteArray &xml, const QString &path, QString *error)
{
    return apply(parseChart(xml, path), path, error);
}

bool ChartEditor::apply(const ChartLoadResult &r, const QString &path, QString *error)
{
    if (!r.ok) {
        if (error) {
            QStringList lines;
            for (const auto &x : r.diagnostics)
                lines << x.format();
            *error = lines.join(QLatin1Char('\n'));
        }
        return false;
    }
    // A chart without any positions (written by hand or by another tool, or just imported) is laid
    // out automatically; a chart with positions keeps them (the student's own layout).
    Layout layout = r.layout;
    if (layout.nodes.isEmpty() && !r.chart.nodes.isEmpty()) {
        const AutoLayoutResult a = ks::editor::autoLayout(r.chart);
        layout = a.layout;
    }
    m_doc->reset(r.chart, completeLayout(r.chart, layout), path);
    m_compileDiagnostics.clear();
    zoomToFit();
    return true;
}

bool ChartEditor::save(const QString &path, QString *error)
{
    return m_doc->save(path, error);
}

bool ChartEditor::exportImage(const QString &path, QString *error)
{
    return exportScene(m_scene, path, m_doc->chart().name, error);
}

void ChartEditor::setActiveState(const QString &id)
{
    m_scene->setActiveState(id);
}

void ChartEditor::setCompact(bool compact)
{
    m_panelsAuto = false;
    showPanels(!compact);
}

void ChartEditor::showPanels(bool on)
{
    if (m_panelsAction->isChecked() != on)
        m_panelsAction->setChecked(on);   // comes back here through toggled
    m_palette->setVisible(on);
    m_side->setVisible(on);
    m_diagList->setVisible(on);
}

void ChartEditor::resizeEvent(QResizeEvent *e)
{
    QWidget::resizeEvent(e);
    // Narrow (a laptop with the simulation beside the chart): the diagram gets the whole width
    // until the student shows the panels ("Panels").
    if (m_panelsAuto)
        showPanels(width() >= kPanelsFromWidth);
}

bool ChartEditor::isCompact() const { return m_side->isHidden(); }

QString ChartEditor::activeState() const { return m_scene->activeState(); }
QString ChartEditor::flashedTransition() const { return m_scene->flashedTransition(); }

void ChartEditor::flashTransition(const QString &id, int duration_ms)
{
    if (!m_flashTimer) {
        m_flashTimer = new QTimer(this);
        m_flashTimer->setSingleShot(true);
        connect(m_flashTimer, &QTimer::timeout, this, [this] { m_scene->setFlashedTransition({}); });
    }
    m_flashTimer->stop();
    m_scene->setFlashedTransition(id);
    if (!id.isEmpty() && duration_ms > 0)
        m_flashTimer->start(duration_ms);
}

void ChartEditor::setBreakpointMarks(const QSet<QString> &ids)
{
    m_scene->setBreakpointMarks(ids);
}

void ChartEditor::selectElement(const QString &id)
{
    m_scene->setSelectedIds(id.isEmpty() ? QStringList() : QStringList{id});
    if (!id.isEmpty())
        m_view->ensureVisible(QRectF(m_scene->anchorOf(id), QSizeF(1, 1)), 80, 80);
}

void ChartEditor::selectElementAtGeneratedLine(int line)
{
    const QString id = m_code.elementAtLine(line);
    if (!id.isEmpty() && !(selectedIds().size() == 1 && selectedIds().first() == id))
        selectElement(id);
}

void ChartEditor::startRename(const QString &id)
{
    const Node *n = m_doc->chart().node(id);
    if (!n || n->kind == NodeKind::Initial)
        return;
    m_renaming = id;
    const QRectF r = m_doc->layout().nodes.value(id);
    const QPoint tl = m_view->mapFromScene(r.topLeft());
    const QPoint tr = m_view->mapFromScene(r.topRight());
    m_rename->setGeometry(tl.x(), tl.y(), std::max(120, tr.x() - tl.x()), 24);
    m_rename->setText(n->name);
    m_rename->selectAll();
    m_rename->show();
    m_rename->setFocus();
}

void ChartEditor::commitRename()
{
    if (m_renaming.isEmpty())
        return;
    const QString id = m_renaming;
    m_renaming.clear();
    m_rename->hide();
    const Node *n = m_doc->chart().node(id);
    if (n && n->name != m_rename->text().trimmed()) {
        QString err;
        if (!m_doc->setField(id, ChartField::Name, m_rename->text().trimmed(), &err)) {
            refreshDiagnostics({{Severity::Error, QString(), 0, 0, id, QStringLiteral("name"), err, QString(),
                                 QStringLiteral("name")}});
        }
    }
    m_view->setFocus();
}

void ChartEditor::tidyLayout()
{
    autoLayout();
}

bool ChartEditor::autoLayout()
{
    const QSizeF room = m_view->viewport()->size().width() > 200 ? QSizeF(m_view->viewport()->size())
                                                                 : QSizeF(1200, 560);
    const AutoLayoutResult r = ks::editor::autoLayout(m_doc->chart(), room);
    m_doc->setLayout(r.layout, tr("Auto layout"));
    zoomToFit();
    if (!r.ok)
        refreshDiagnostics({ChartDiagnostic{Severity::Warning, m_doc->filePath(), 0, 0, QString(), QString(),
                                            r.error + tr(" - the simple layered layout was used instead"),
                                            QString(), QStringLiteral("layout")}});
    return r.ok;
}

void ChartEditor::checkCompiles()
{
    m_compileDiagnostics = codegen::checkCompiles(m_code);
    refreshDiagnostics();
}

void ChartEditor::copySelection()
{
    const ChartSnapshot f = m_doc->copy(selectedIds());
    if (f.chart.nodes.isEmpty())
        return;
    auto *m = new QMimeData;
    const QByteArray xml = serializeChart(f.chart, f.layout);
    m->setData(QString::fromLatin1(kFragmentMime), xml);
    m->setText(QString::fromUtf8(xml));
    QApplication::clipboard()->setMimeData(m);
}

void ChartEditor::paste()
{
    const QMimeData *m = QApplication::clipboard()->mimeData();
    if (!m || !m->hasFormat(QString::fromLatin1(kFragmentMime)))
        return;
    const ChartLoadResult r = parseChart(m->data(QString::fromLatin1(kFragmentMime)));
    if (!r.ok && r.chart.nodes.isEmpty())
        return;
    const QStringList ids = m_doc->paste({r.chart, r.layout}, QPointF(2 * kGridSize, 2 * kGridSize));
    m_scene->setSelectedIds(ids);
}

void ChartEditor::deleteSelection()
{
    if (!selectedIds().isEmpty())
        m_doc->removeElements(selectedIds());
}

void ChartEditor::zoomBy(double factor)
{
    m_view->fitting = false;
    m_view->scale(factor, factor);
}

void ChartEditor::zoomToFit()
{
    m_view->fitting = true;
    fitView();
}

void ChartEditor::fitView()
{
    // Never larger than zoom 1 (the fonts' own size); smaller only when the chart does not fit.
    m_view->fitInView(m_scene->chartBounds(), Qt::KeepAspectRatio);
    if (m_view->transform().m11() > 1.0) {
        m_view->setTransform(QTransform());
        m_view->centerOn(m_scene->chartBounds().center());
    }
}

double ChartEditor::zoom() const
{
    return m_view->transform().m11();
}

void ChartEditor::onSemanticsChanged()
{
    codegen::CodegenOptions o;
    o.sourceName = QFileInfo(m_doc->filePath()).fileName();
    m_code = codegen::generateC(m_doc->chart(), o);
    m_compileDiagnostics.clear(); // stale after an edit; "Check C" runs the compiler again
    m_refreshing = true;
    m_codeView->setPlainText(m_code.ok ? m_code.text
                                       : tr("/* The chart has errors; see the list under the diagram. */"));
    m_refreshing = false;
    refreshDiagnostics();
    onSelection(selectedIds());
    emit generatedCodeChanged();
}

void ChartEditor::refreshDiagnostics(const ChartDiagnostics &extra)
{
    m_diagnostics = m_code.diagnostics + m_compileDiagnostics + extra;
    m_scene->setDiagnostics(m_diagnostics);
    m_diagList->clear();
    for (const auto &d : m_diagnostics) {
        QString where;
        if (const Node *n = m_doc->chart().node(d.element))
            where = n->name.isEmpty() ? n->id : n->name;
        else if (m_doc->chart().transition(d.element))
            where = d.element;
        auto *it = new QListWidgetItem(
            (d.severity == Severity::Error ? tr("error: ") : tr("warning: ")) +
                (where.isEmpty() ? QString() : where + (d.field.isEmpty() ? QString() : QLatin1Char('.') + d.field) +
                                                   QStringLiteral(": ")) +
                d.message + (d.hint.isEmpty() ? QString() : QStringLiteral(" (") + d.hint + QLatin1Char(')')),
            m_diagList);
        it->setData(Qt::UserRole, d.element);
        it->setForeground(d.severity == Severity::Error ? QColor(190, 30, 30) : QColor(160, 100, 0));
    }
    if (m_diagnostics.isEmpty())
        new QListWidgetItem(tr("No findings."), m_diagList);
}

void ChartEditor::onSelection(const QStringList &ids)
{
    refreshProperties();
    QVector<int> lines;
    for (const auto &id : ids)
        lines += m_code.linesOfElement(id);
    std::sort(lines.begin(), lines.end());
    QList<QTextEdit::ExtraSelection> marks;
    for (int l : lines) {
        QTextEdit::ExtraSelection s;
        s.cursor = QTextCursor(m_codeView->document()->findBlockByNumber(l - 1));
        s.format.setBackground(QColor(220, 235, 255));
        s.format.setProperty(QTextFormat::FullWidthSelection, true);
        marks << s;
    }
    m_codeView->setExtraSelections(marks);
    if (!lines.isEmpty() && !m_codeView->hasFocus()) {
        m_refreshing = true;
        m_codeView->setTextCursor(QTextCursor(m_codeView->document()->findBlockByNumber(lines.first() - 1)));
        m_codeView->centerCursor();
        m_refreshing = false;
    }
    emit selectionChanged(ids);
    emit generatedLinesSelected(lines);
}

void ChartEditor::refreshProperties()
{
    m_refreshing = true;
    const Chart &c = m_doc->chart();
    const QStringList sel = selectedIds();
    const Node *n = sel.size() == 1 ? c.node(sel.first()) : nullptr;
    const Transition *t = sel.size() == 1 ? c.transition(sel.first()) : nullptr;
    auto setPlain = [](QPlainTextEdit *e, const QString &s) {
        if (e->toPlainText() != s)
            e->setPlainText(s);
    };
    if (n && n->kind != NodeKind::Initial) {
        m_props->setCurrentIndex(1);
        m_stateName->setText(n->name);
        setPlain(m_entry, n->entry);
        setPlain(m_during, n->during);
        setPlain(m_exit, n->exit);
        setPlain(m_stateComment, n->comment);
        const bool state = n->kind == NodeKind::State;
        m_entry->setEnabled(state);
        m_during->setEnabled(state);
        m_exit->setEnabled(state);
    } else if (t) {
        m_props->setCurrentIndex(2);
        m_guard->setText(t->guard);
        m_after->setValue(t->after_ms);
        m_priority->setRange(1, std::max(1, int(c.outgoing(t->source).size())));
        m_priority->setValue(t->priority);
        setPlain(m_action, t->action);
        setPlain(m_transComment, t->comment);
    } else {
        m_props->setCurrentIndex(0);
        m_chartName->setText(c.name);
        setPlain(m_chartComment, c.comment);
        m_vars->setRowCount(int(c.variables.size()));
        for (int r = 0; r < c.variables.size(); ++r) {
            const Variable &v = c.variables[r];
            auto *name = new QTableWidgetItem(v.name);
            name->setData(Qt::UserRole, v.id);
            m_vars->setItem(r, 0, name);
            m_vars->setItem(r, 1, new QTableWidgetItem(v.type));
            m_vars->setItem(r, 2, new QTableWidgetItem(v.initial));
            auto *k = new QTableWidgetItem;
            k->setFlags(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled);
            k->setCheckState(v.isConstant ? Qt::Checked : Qt::Unchecked);
            m_vars->setItem(r, 3, k);
        }
    }
    m_refreshing = false;
}

bool exportChartFile(const QString &chartPath, const QString &outPath, QString *error)
{
    ChartDocument doc;
    ChartDiagnostics d;
    if (!doc.load(chartPath, &d)) {
        if (error) {
            QStringList lines;
            for (const auto &x : d)
                lines << x.format();
            *error = lines.join(QLatin1Char('\n'));
        }
        return false;
    }
    doc.reset(doc.chart(), completeLayout(doc.chart(), doc.layout()), chartPath);
    ChartScene scene(&doc);
    return exportScene(&scene, outPath, doc.chart().name, error);
}

} // namespace ks::editor
