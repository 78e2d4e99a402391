// chart_scene.h - the diagram: items mirror the ChartDocument; mouse tools turn gestures into edits.
#pragma once

#include "ks/editor/chart_diagnostic.h"
#include "ks/editor/chart_document.h"

#include <QGraphicsScene>
#include <QPointer>
#include <QSet>

class QGraphicsLineItem;
class QGraphicsRectItem;

namespace ks::editor {

/** What a left-button gesture on the canvas does. */
enum class ChartTool {
    Select,     ///< click selects, drag moves (snapped to the grid), drag on empty space selects a box
    AddState,   ///< click places a state, drag draws its rectangle (inside a state = a child)
    AddInitial, ///< click places the initial pseudo-state of the state under the cursor (or the top level)
    AddHistory, ///< click places a shallow history inside the state under the cursor
    Connect,    ///< drag from one node to another makes a transition (Alt+drag does it in any tool)
};

/**
 * Scene of one chart. Rebuilt from the document on every change (charts are small); the scene
 * never edits the chart except through the document's commands.
 */
class ChartScene : public QGraphicsScene {
    Q_OBJECT
public:
    explicit ChartScene(ChartDocument *doc, QObject *parent = nullptr);

    ChartDocument *document() const { return m_doc; }
    void setTool(ChartTool tool);
    ChartTool tool() const { return m_tool; }
    /** Ids of the selected nodes and transitions. */
    QStringList selectedIds() const { return m_selection; }
    void setSelectedIds(const QStringList &ids);
    /** Highlights the active state (debugger); empty clears. */
    void setActiveState(const QString &id);
    /** The highlighted active state, empty if none. */
    QString activeState() const { return m_active; }
    /** Draws a transition highlighted (the one that just fired); empty clears. */
    void setFlashedTransition(const QString &id);
    QString flashedTransition() const { return m_flash; }
    /** Elements (states, transitions) that carry a breakpoint: drawn with a marker dot. */
    void setBreakpointMarks(const QSet<QString> &ids);
    QSet<QString> breakpointMarks() const { return m_breakMarks; }
    /** Marks elements with findings (validation, compiler). */
    void setDiagnostics(const ChartDiagnostics &d);
    /** Scene position of an element's centre (node) or label (transition). */
    QPointF anchorOf(const QString &id) const;
    /** Box of a transition's label as drawn (scene coordinates); empty for an unknown id. */
    QRectF labelRectOf(const QString &id) const;
    /** The priority badge of a transition (empty for one from a pseudo-state). */
    QRectF priorityRectOf(const QString &id) const;
    /** The (wrapped, elided) label text drawn on a transition. */
    QString labelTextOf(const QString &id) const;
    /** The tooltip shown when hovering an element (full guard/action, entry/during/exit, findings). */
    QString toolTipOf(const QString &id) const;
    /** The node id under a scene point (innermost), or empty. */
    QString nodeAt(const QPointF &p) const;
    /** The element id (node or transition) under a scene point, or empty. */
    QString elementAt(const QPointF &p) const;
    /** Bounding rectangle of everything drawn, with a margin. */
    QRectF chartBounds() const;
    /** Grid drawing on/off (off for exports). */
    void setShowGrid(bool on) { m_showGrid = on; update(); }

signals:
    void selectionChangedIds(const QStringList &ids);
    /** A double click on a node: the editor opens the inline rename there. */
    void renameRequested(const QString &id);

public slots:
    void rebuild();

protected:
    void mousePressEvent(QGraphicsSceneMouseEvent *e) override;
    void mouseMoveEvent(QGraphicsSceneMouseEvent *e) override;
    void mouseReleaseEvent(QGraphicsSceneMouseEvent *e) override;
    void mouseDoubleClickEvent(QGraphicsSceneMouseEvent *e) override;
    void drawBackground(QPainter *p, const QRectF &rect) override;

private:
    enum class Drag { None, Move, Resize, Connect, Rubber, Create, Label };
    void select(const QStringList &ids);
    QString containerAt(const QPointF &p, const QStringList &exclude = {}) const;

    ChartDocument *m_doc;
    ChartTool m_tool = ChartTool::Select;
    QStringList m_selection;
    QString m_active;
    QString m_flash;
    QSet<QString> m_breakMarks;
    QMap<QString, QStringList> m_marks; // id -> messages
    QMap<QString, bool> m_markIsError;
    bool m_showGrid = true;

    Drag m_drag = Drag::None;
    QPointF m_pressPos;
    QPointF m_startTopLeft;
    QString m_dragNode;
    QPointF m_startLabel;
    int m_dragId = 0;
    QGraphicsLineItem *m_connectLine = nullptr;
    QGraphicsRectItem *m_rubber = nullptr;
};

} // namespace ks::editor
