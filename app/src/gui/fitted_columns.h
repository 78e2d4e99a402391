// fitted_columns.h - name/value trees (Sensors, Variables) whose columns are sized to their content.
#pragma once

class QTreeWidget;

namespace ks::app {

/** Widest text of `column` over all items (indentation included; first-column-spanned rows skipped), px. */
int columnContentWidth(const QTreeWidget *tree, int column, bool bold);

/**
 * Sizes a two-column (name, value) tree: with room for both, the name column takes its content width
 * and the value column the rest; when narrow, the values keep their width and the names give way
 * (down to half the width), then both elide ("…", the full text in each cell's tooltip).
 */
void fitNameValueColumns(QTreeWidget *tree, int nameWidth, int valueWidth);

} // namespace ks::app
