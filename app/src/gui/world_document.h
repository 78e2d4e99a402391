// world_document.h - the edited world: the only mutator of the WorldDef, every change an undo command.
#pragma once

#include <QObject>
#include <QString>

#include "ks/sim/world.h"

class QUndoStack;

namespace ks::app {

/**
 * Holds the world shown and simulated. Editing goes through these methods only; each pushes a
 * command on undoStack() (drags with the same `dragId` merge into one step). Reset of a run
 * re-reads world(), so edits survive it.
 */
class WorldDocument : public QObject {
    Q_OBJECT
public:
    explicit WorldDocument(QObject *parent = nullptr);
    ~WorldDocument() override;

    /** Replaces the world without an undo step (opening a file, choosing a bundled world). */
    void load(const ks::sim::WorldDef &world);
    const ks::sim::WorldDef &world() const { return m_world; }
    QUndoStack *undoStack() const { return m_undo; }
    /** True when edited since load() or the last save. */
    bool isModified() const;

    int addObstacle(const ks::sim::ObstacleDef &obstacle);
    /** Changes one obstacle (move, rotate, resize); `dragId` > 0 merges consecutive edits. */
    void setObstacle(int index, const ks::sim::ObstacleDef &obstacle, int dragId = 0);
    void removeObstacle(int index);
    void addFloor(const ks::sim::Polygon &outline);
    void addHole(const ks::sim::HoleDef &hole);
    void addRamp(const ks::sim::RampDef &ramp);
    void setRamp(int index, const ks::sim::RampDef &ramp, int dragId = 0);
    void setHole(int index, const ks::sim::HoleDef &hole, int dragId = 0);
    void removeHole(int index);
    void removeRamp(int index);
    void setStart(const ks::sim::Pose &start, int dragId = 0);

    /** A fresh id for a drag gesture (edits with the same id merge into one undo step). */
    int newDragId() { return ++m_lastDragId; }

    /** Writes the world as JSON (ks::sim::worldToJson) atomically; the path becomes its source. */
    bool saveAs(const QString &path, QString *error);

signals:
    /** The world changed (edit, undo, redo, load). */
    void changed();

private:
    friend class WorldEditCommand;
    void apply(const ks::sim::WorldDef &world);
    void push(const QString &text, const ks::sim::WorldDef &after, int mergeKey);
    template <typename T>
    void editAt(std::vector<T> ks::sim::WorldDef::*member, int index, const T *value, const QString &text,
                int dragId);
    template <typename T>
    void append(std::vector<T> ks::sim::WorldDef::*member, const T &value, const QString &text);

    ks::sim::WorldDef m_world;
    QUndoStack *m_undo = nullptr;
    int m_lastDragId = 0;
};

} // namespace ks::app
