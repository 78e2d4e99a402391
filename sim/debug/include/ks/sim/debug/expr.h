// ks/sim/debug/expr.h - C condition expressions over a trace row (breakpoints, guards, "why not").
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ks/sim/trace.h"

namespace ks::sim::debug {

/** The two C arithmetic types an expression works in (bool and comparisons are int, as in C). */
enum class ExprType { Int, Double };

/** A value: integer (64-bit, wraps instead of overflowing) or double. */
struct ExprValue {
    ExprType type = ExprType::Int;
    int64_t i = 0;
    double d = 0.0;

    static ExprValue ofInt(int64_t v) { return {ExprType::Int, v, 0.0}; }
    static ExprValue ofDouble(double v) { return {ExprType::Double, 0, v}; }
    /** C truth: non-zero is true. */
    bool truthy() const { return type == ExprType::Int ? i != 0 : d != 0.0; }
    double asDouble() const { return type == ExprType::Int ? static_cast<double>(i) : d; }
    /** "120", "-45.5", "0.25" (doubles with up to 6 significant decimals, never "1e+02" for small values). */
    std::string format() const;
};

/** A chart variable the caller provides: its name and whether it is an integer or a double. */
struct VariableDecl {
    std::string name;
    ExprType type = ExprType::Int;
};

/** What identifiers mean beyond the built-in fields (state names, chart variables). */
struct ExprOptions {
    /** State names by id (names[id]); each name becomes an integer constant, and `state` prints by name. */
    std::vector<std::string> stateNames;
    /** Chart (or controller) variables; at evaluation, ExprEnv::variables[k] is the value of variables[k]. */
    std::vector<VariableDecl> variables;
};

/** What an expression is evaluated against: one row plus the run's constants and variable values. */
struct ExprEnv {
    ExprEnv() = default;
    /** An environment over `r` (the row must outlive the evaluation). */
    ExprEnv(const TraceRow *r, bool simulator = true, std::span<const double> values = {})
        : row(r), isSimulator(simulator), variables(values)
    {
    }
    const TraceRow *row = nullptr;          ///< required
    bool isSimulator = true;                ///< value of `isSimulator`
    std::span<const double> variables;      ///< in ExprOptions::variables order; missing values read 0
};

/** A compile error: what, and where (1-based column into the expression text). */
struct ExprError {
    int column = 0;
    std::string message;   ///< "unknown field 'sensors.bumpLeft' at column 1; did you mean ...?"
};

/** Result of one evaluation. Runtime faults (integer division by zero, bad shift) give ok = false. */
struct ExprResult {
    bool ok = true;
    ExprValue value;
    std::string error;     ///< "division by zero at column 7", empty when ok
};

/** One identifier of an expression with its value in a given environment ("netDistance = 120"). */
struct ExprBinding {
    std::string name;
    std::string value;
};

/**
 * A compiled condition expression in C syntax: literals (int, hex, float, true/false), the row's
 * fields as the controller sees them (sensors.<field> spelled as in KobukiSensors_t, netDistance,
 * netAngle, accelAxes.x/y/z, isSimulator, t, tick, state), state names, chart variables; operators
 * ! ~ - + * / % << >> < <= > >= == != & ^ | && || ?: with C precedence and C integer/double rules;
 * abs() (int, as in C) and fabs(). Compiled once to a flat tree; evaluation allocates nothing.
 * Copyable and cheap to move.
 */
class Expr {
public:
    /** Compiles `text`; on failure returns nullopt and fills *error (if given). Never throws. */
    static std::optional<Expr> compile(std::string_view text, const ExprOptions &options = {},
                                       ExprError *error = nullptr);

    /** Evaluates on env; never crashes, whatever the row or variable values. */
    ExprResult evaluate(const ExprEnv &env) const;

    /** True when the expression evaluates without fault to a non-zero value. */
    bool holds(const ExprEnv &env) const;

    /** Every distinct identifier the expression reads (fields, variables; not state-name constants), with its value. */
    std::vector<ExprBinding> bindings(const ExprEnv &env) const;

    /** The source text as given. */
    const std::string &text() const;

    /** The static C type of the whole expression. */
    ExprType type() const;

    /** Top-level operands of a chain of && (the whole expression when it is not one), as source text. */
    std::vector<std::string> conjuncts() const;

    struct Program;   ///< implementation detail (shared, immutable)

private:
    explicit Expr(std::shared_ptr<const Program> program);
    std::shared_ptr<const Program> m_program;
};

/** One field of a trace row as an expression names it, with its value (for "show every sensor"). */
struct FieldValue {
    std::string name;      ///< "sensors.bumps_wheelDrops.bumpLeft"
    std::string value;     ///< "1"
};

/** All built-in fields of a row, in KobukiSensors_t order, then the controller inputs and time. */
std::vector<FieldValue> rowFields(const TraceRow &row, bool isSimulator = true);

/** All names the expression language knows (fields, functions, constants), for completion and help. */
std::vector<std::string> builtinNames();

/** `names[id]` when in range and non-empty, else the number ("-1" prints as "unknown"). */
std::string stateName(int32_t id, const std::vector<std::string> &names);

} // namespace ks::sim::debug
