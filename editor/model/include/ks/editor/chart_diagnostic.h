// chart_diagnostic.h - an error or warning about a chart: what, where (file line / element / field), how to fix.
#pragma once

#include <QString>
#include <QVector>

namespace ks::editor {

enum class Severity { Error, Warning };

/** One finding about a chart file or chart element. Lines are 1-based, 0 = not applicable. */
struct ChartDiagnostic {
    Severity severity = Severity::Error;
    QString file;
    int line = 0;
    int column = 0;
    QString element;     ///< node/transition/variable id ("S3"), or an XML element name for loader errors
    QString field;       ///< "guard", "action", "entry", "during", "exit", "name", an XML attribute...
    QString message;
    QString hint;
    QString code;        ///< stable kind, e.g. "unreachable", "no-initial", "compile"
    /** "file:line:column: error: message [element.field] (hint)". */
    QString format() const;
};

using ChartDiagnostics = QVector<ChartDiagnostic>;

/** True when any diagnostic is an error. */
bool hasErrors(const ChartDiagnostics &d);

} // namespace ks::editor
