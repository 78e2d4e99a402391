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

namespace {
/** Copy of `world` with element `index` of the list `member` replaced (or erased when !value). */
template <typename T>
bool editList(ks::sim::WorldDef &world, std::vector<T> ks::sim::WorldDef::*member, int index,
              const T *value)
{
    auto &list = world.*member;
    if (index < 0 || index >= static_cast<int>(list.size()))
        return false;
    if (value)
        list[static_cast<size_t>(index)] = *value;
    else
        list.erase(list.begin() + index);
    return true;
}
} // namespace

template <typename T>
void WorldDocument::editAt(std::vector<T> ks::sim::WorldDef::*member, int index, const T *value,
                           const QString &text, int dragId)
{
    auto w = m_world;
    if (editList(w, member, index, value))
        push(text, w, dragId);
}

template <typename T>
void WorldDocument::append(std::vector<T> ks::sim::WorldDef::*member, const T &value, const QString &text)
{
    auto w = m_world;
    (w.*member).push_back(value);
    push(text, w, 0);
}

int WorldDocument::addObstacle(const ks::sim::ObstacleDef &obstacle)
{
    append(&ks::sim::WorldDef::obstacles, obstacle, tr("Add obstacle"));
    return static_cast<int>(m_world.obstacles.size()) - 1;
}

void WorldDocument::setObstacle(int index, const ks::sim::ObstacleDef &obstacle, int dragId)
{
    editAt(&ks::sim::WorldDef::obstacles, index, &obstacle, tr("Edit obstacle"), dragId);
}

void WorldDocument::removeObstacle(int index)
{
    editAt<ks::sim::ObstacleDef>(&ks::sim::WorldDef::obstacles, index, nullptr, tr("Delete obstacle"), 0);
}

void WorldDocument::addFloor(const ks::sim::Polygon &outline)
{
    append(&ks::sim::WorldDef::floors, outline, tr("Add floor"));
}

void WorldDocument::addHole(const ks::sim::HoleDef &hole) { append(&ks::sim::WorldDef::holes, hole, tr("Add hole")); }

void WorldDocument::addRamp(const ks::sim::RampDef &ramp) { append(&ks::sim::WorldDef::ramps, ramp, tr("Add ramp")); }

void WorldDocument::setRamp(int index, const ks::sim::RampDef &ramp, int dragId)
{
    editAt(&ks::sim::WorldDef::ramps, index, &ramp, tr("Edit ramp"), dragId);
}

void WorldDocument::setHole(int index, const ks::sim::HoleDef &hole, int dragId)
{
    editAt(&ks::sim::WorldDef::holes, index, &hole, tr("Move hole"), dragId);
}

void WorldDocument::removeHole(int index)
{
    editAt<ks::sim::HoleDef>(&ks::sim::WorldDef::holes, index, nullptr, tr("Delete hole"), 0);
}

void WorldDocument::removeRamp(int index)
{
    editAt<ks::sim::RampDef>(&ks::sim::WorldDef::ramps, index, nullptr, tr("Delete ramp"), 0);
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
