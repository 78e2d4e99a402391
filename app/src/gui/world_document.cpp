// world_document.cpp - whole-world snapshot commands: worlds are small, so before/after copies are simple.
#include "gui/world_document.h"

#include "gui/workspace.h"

#include <QUndoStack>

namespace ks::app {

/** One edit: the world before and after; merges with the next edit of the same drag. */
class WorldEditCommand : public QUndoCommand {
public:
    WorldEditCommand(WorldDocument *doc, const QString &text, ks::sim::WorldDef before,
                     ks::sim::WorldDef after, int mergeKey)
        : QUndoCommand(text), m_doc(doc), m_before(std::move(before)), m_after(std::move(after)),
          m_mergeKey(mergeKey)
    {
    }
    void undo() override { m_doc->apply(m_before); }
    void redo() override { m_doc->apply(m_after); }
    int id() const override { return m_mergeKey > 0 ? 1 : -1; }
    bool mergeWith(const QUndoCommand *other) override
    {
        const auto *o = static_cast<const WorldEditCommand *>(other);
        if (o->m_mergeKey != m_mergeKey)
            return false;
        m_after = o->m_after;
        return true;
    }

private:
    WorldDocument *m_doc;
    ks::sim::WorldDef m_before;
    ks::sim::WorldDef m_after;
    int m_mergeKey;
};

WorldDocument::WorldDocument(QObject *parent) : QObject(parent), m_undo(new QUndoStack(this)) {}

WorldDocument::~WorldDocument() = default;

void WorldDocument::load(const ks::sim::WorldDef &world)
{
    m_undo->clear();
    m_world = world;
    m_undo->setClean();
    emit changed();
}

bool WorldDocument::isModified() const { return !m_undo->isClean(); }

void WorldDocument::apply(const ks::sim::WorldDef &world)
{
    m_world = world;
    emit changed();
}

void WorldDocument::push(const QString &text, const ks::sim::WorldDef &after, int mergeKey)
{
    m_undo->push(new WorldEditCommand(this, text, m_world, after, mergeKey));
}

int WorldDocument::addObstacle(const ks::sim::ObstacleDef &obstacle)
{
    auto w = m_world;
    w.obstacles.push_back(obstacle);
    push(tr("Add obstacle"), w, 0);
    return static_cast<int>(m_world.obstacles.size()) - 1;
}

void WorldDocument::setObstacle(int index, const ks::sim::ObstacleDef &obstacle, int dragId)
{
    if (index < 0 || index >= static_cast<int>(m_world.obstacles.size()))
        return;
    auto w = m_world;
    w.obstacles[static_cast<size_t>(index)] = obstacle;
    push(tr("Edit obstacle"), w, dragId);
}

void WorldDocument::removeObstacle(int index)
{
    if (index < 0 || index >= static_cast<int>(m_world.obstacles.size()))
        return;
    auto w = m_world;
    w.obstacles.erase(w.obstacles.begin() + index);
    push(tr("Delete obstacle"), w, 0);
}

void WorldDocument::addFloor(const ks::sim::Polygon &outline)
{
    auto w = m_world;
    w.floors.push_back(outline);
    push(tr("Add floor"), w, 0);
}

void WorldDocument::addHole(const ks::sim::HoleDef &hole)
{
    auto w = m_world;
    w.holes.push_back(hole);
    push(tr("Add hole"), w, 0);
}

void WorldDocument::addRamp(const ks::sim::RampDef &ramp)
{
    auto w = m_world;
    w.ramps.push_back(ramp);
    push(tr("Add ramp"), w, 0);
}

void WorldDocument::setRamp(int index, const ks::sim::RampDef &ramp, int dragId)
{
    if (index < 0 || index >= static_cast<int>(m_world.ramps.size()))
        return;
    auto w = m_world;
    w.ramps[static_cast<size_t>(index)] = ramp;
    push(tr("Edit ramp"), w, dragId);
}

void WorldDocument::setHole(int index, const ks::sim::HoleDef &hole, int dragId)
{
    if (index < 0 || index >= static_cast<int>(m_world.holes.size()))
        return;
    auto w = m_world;
    w.holes[static_cast<size_t>(index)] = hole;
    push(tr("Move hole"), w, dragId);
}

void WorldDocument::removeHole(int index)
{
    if (index < 0 || index >= static_cast<int>(m_world.holes.size()))
        return;
    auto w = m_world;
    w.holes.erase(w.holes.begin() + index);
    push(tr("Delete hole"), w, 0);
}

void WorldDocument::removeRamp(int index)
{
    if (index < 0 || index >= static_cast<int>(m_world.ramps.size()))
        return;
    auto w = m_world;
    w.ramps.erase(w.ramps.begin() + index);
    push(tr("Delete ramp"), w, 0);
}

void WorldDocument::setStart(const ks::sim::Pose &start, int dragId)
{
    auto w = m_world;
    w.start = start;
    push(tr("Move start pose"), w, dragId);
}

bool WorldDocument::saveAs(const QString &path, QString *error)
{
    if (!writeFileAtomically(path, QByteArray::fromStdString(ks::sim::worldToJson(m_world)), error))
        return false;
    m_world.sourcePath = path.toStdString();
    m_undo->setClean();
    return true;
}

} // namespace ks::app
