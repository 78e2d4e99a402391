// chart_diagnostic.cpp - formatting of chart diagnostics.
#include "ks/editor/chart_diagnostic.h"

namespace ks::editor {

QString ChartDiagnostic::format() const
{
    QString s;
    if (!file.isEmpty())
        s += file + QLatin1Char(':');
    if (line > 0) {
        s += QString::number(line) + QLatin1Char(':');
        if (column > 0)
            s += QString::number(column) + QLatin1Char(':');
    }
    if (!s.isEmpty())
        s += QLatin1Char(' ');
    s += severity == Severity::Error ? QStringLiteral("error: ") : QStringLiteral("warning: ");
    s += message;
    if (!element.isEmpty() || !field.isEmpty()) {
        s += QStringLiteral(" [") + element;
        if (!field.isEmpty())
            s += (element.isEmpty() ? QString() : QStringLiteral(".")) + field;
        s += QLatin1Char(']');
    }
    if (!hint.isEmpty())
        s += QStringLiteral(" (") + hint + QLatin1Char(')');
    return s;
}

bool hasErrors(const ChartDiagnostics &d)
{
    for (const auto &x : d)
        if (x.severity == Severity::Error)
            return true;
    return false;
}

} // namespace ks::editor
