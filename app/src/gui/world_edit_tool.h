// world_edit_tool.h - mouse editing of the world in the simulation view (obstacles, regions, start pose).
#pragma once

#include <QObject>

#include "ks/sim/world.h"

class QMouseEvent;
class QPainter;

namespace ks::app {

class SimView;
class WorldDocument;

/**
 * The world editor's interaction. Every change goes through WorldDocument (undoable; a drag is
 * one step). Select mode: click to select, drag to move, drag the round handle to rotate, the
 * square handle to resize, Delete to remove; drag the start pose's body to move it and its
 * heading handle to turn it. Add modes place a box or a cylinder; draw modes collect a polygon
 * (click per corner, double-click or Enter to finish, Esc to cancel).
 */
class WorldEditTool : public QObject {
    Q_OBJECT
public:
    enum class Mode { Select, AddBox, AddCylinder, DrawFloor, DrawHole, DrawRamp };
    Q_ENUM(Mode)
    enum class Kind { None, Obstacle, Hole, Ramp, Start };

    explicit WorldEditTool(WorldDocument *document, QObject *parent = nullptr);

    void setMode(Mode mode);
    Mode mode() const { return m_mode; }
    Kind selectedKind() const { return m_kind; }
    int selectedIndex() const { return m_index; }
    void select(Kind kind, int index);
    /** Deletes the selection (obstacle, hole or ramp). */
    void deleteSelection();

    // Input from the view, in widget coordinates; true when consumed.
    bool mousePress(const SimView &view, QMouseEvent *event);
    bool mouseMove(const SimView &view, QMouseEvent *event);
    bool mouseRelease(const SimView &view, QMouseEvent *event);
    bool mouseDoubleClick(const SimView &view, QMouseEvent *event);
    bool keyPress(int key);
    /** Selection handles and the polygon being drawn. */
    void paintOverlay(QPainter &painter, const SimView &view) const;

signals:
    void selectionChanged();
    void modeChanged(ks::app::WorldEditTool::Mode mode);

private:
    enum class Drag { None, Move, Rotate, Resize, StartMove, StartTurn };
    ks::sim::Vec2 rotateHandle(const ks::sim::ObstacleDef &o) const;
    ks::sim::Vec2 resizeHandle(const ks::sim::ObstacleDef &o) const;
    ks::sim::Vec2 startHandle() const;
    void finishPolygon();
    void translateRegion(Kind kind, int index, ks::sim::Vec2 delta);

    WorldDocument *m_doc;
    Mode m_mode = Mode::Select;
    Kind m_kind = Kind::None;
    int m_index = -1;
    Drag m_drag = Drag::None;
    int m_dragId = 0;
    ks::sim::Vec2 m_grab;            ///< world point where the drag started
    ks::sim::Vec2 m_lastWorld;
    ks::sim::Polygon m_drawing;      ///< polygon being drawn
};

} // namespace ks::app
