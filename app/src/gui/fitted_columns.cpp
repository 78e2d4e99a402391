// fitted_columns.cpp - content widths of tree columns and the name/value split.
#include "gui/fitted_columns.h"

#include <QHeaderView>
#include <QTreeWidget>
#include <QTreeWidgetItemIterator>

#include <algorithm>

namespace ks::app {

int columnContentWidth(const QTreeWidget *tree, int column, bool bold)
{
    QFont font = tree->font();
    font.setBold(bold);
    const QFontMetrics fm(font);
    const int padding = 2 * tree->style()->pixelMetric(QStyle::PM_FocusFrameHMargin, nullptr, tree) + 8;
    int widest = 0;
    for (QTreeWidgetItemIterator it(const_cast<QTreeWidget *>(tree)); *it; ++it) {
        const QTreeWidgetItem *item = *it;
        if (column == 0 && item->isFirstColumnSpanned())
            continue;
        int depth = 0;
        for (const QTreeWidgetItem *p = item->parent(); p; p = p->parent())
            ++depth;
        const int indent = column == 0 ? (depth + (tree->rootIsDecorated() ? 1 : 0)) * tree->indentation() : 0;
        widest = std::max(widest, indent + fm.horizontalAdvance(item->text(column)) + padding);
    }
    return widest;
}

void fitNameValueColumns(QTreeWidget *tree, int nameWidth, int valueWidth)
{
    const int avail = tree->viewport()->width();
    int name = nameWidth;
    if (nameWidth + valueWidth > avail)
        name = std::clamp(avail - valueWidth, std::min(nameWidth, avail / 2), nameWidth);
    tree->header()->setSectionResizeMode(0, QHeaderView::Interactive);
    tree->header()->setStretchLastSection(true);
    tree->setTextElideMode(Qt::ElideRight);
    if (tree->columnWidth(0) != name)
        tree->setColumnWidth(0, name);
}

} // namespace ks::app
