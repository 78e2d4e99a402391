// Condition expressions: lexer, precedence-climbing parser to a flat typed tree, evaluator.
//
// Sections: field table · lexer · parser (typing, C conversions) · evaluator · queries.
#include "ks/sim/debug/expr.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <limits>

#include "ks/sim/json.h"   // editDistance for "did you mean" hints

namespace ks::sim::debug {

namespace {

// ---------------------------------------------------------------------------------------------
// Field table: every built-in name, its C type and how to read it from a row.

using GetInt = int64_t (*)(const TraceRow &);
using GetDouble = double (*)(const TraceRow &);

struct FieldDef {
    const char *name;
    ExprType type;
    GetInt getInt;       // when type == Int
    GetDouble getDouble; // when type == Double
};

#define KS_FI(NAME, EXPR) {NAME, ExprType::Int, [](const TraceRow &r) -> int64_t { return EXPR; }, nullptr}
#define KS_FD(NAME, EXPR) {NAME, ExprType::Double, nullptr, [](const TraceRow &r) -> double { return EXPR; }}

const FieldDef kFields[] = {
    KS_FI("sensors.bumps_wheelDrops.wheeldropLeft", r.sensors.bumps_wheelDrops.wheeldropLeft),
    KS_FI("sensors.bumps_wheelDrops.wheeldropRight", r.sensors.bumps_wheelDrops.wheeldropRight),
    KS_FI("sensors.bumps_wheelDrops.bumpLeft", r.sensors.bumps_wheelDrops.bumpLeft),
    KS_FI("sensors.bumps_wheelDrops.bumpCenter", r.sensors.bumps_wheelDrops.bumpCenter),
    KS_FI("sensors.bumps_wheelDrops.bumpRight", r.sensors.bumps_wheelDrops.bumpRight),
    KS_FI("sensors.cliffLeft", r.sensors.cliffLeft),
    KS_FI("sensors.cliffCenter", r.sensors.cliffCenter),
    KS_FI("sensors.cliffRight", r.sensors.cliffRight),
    KS_FI("sensors.cliffLeftSignal", r.sensors.cliffLeftSignal),
    KS_FI("sensors.cliffCenterSignal", r.sensors.cliffCenterSignal),
    KS_FI("sensors.cliffRightSignal", r.sensors.cliffRightSignal),
    KS_FI("sensors.buttons.B0", r.sensors.buttons.B0),
    KS_FI("sensors.buttons.B1", r.sensors.buttons.B1),
    KS_FI("sensors.buttons.B2", r.sensors.buttons.B2),
    KS_FI("sensors.LeftWheelEncoder", r.sensors.LeftWheelEncoder),
    KS_FI("sensors.RightWheelEncoder", r.sensors.RightWheelEncoder),
    KS_FI("sensors.LeftWheelCurrent", r.sensors.LeftWheelCurrent),
    KS_FI("sensors.RightWheelCurrent", r.sensors.RightWheelCurrent),
    KS_FI("sensors.LeftWheelPWM", r.sensors.LeftWheelPWM),
    KS_FI("sensors.RightWheelPWM", r.sensors.RightWheelPWM),
    KS_FI("sensors.LeftWheelOverCurrent", r.sensors.LeftWheelOverCurrent),
    KS_FI("sensors.RightWheelOverCurrent", r.sensors.RightWheelOverCurrent),
    KS_FI("sensors.TimeStamp", r.sensors.TimeStamp),
    KS_FI("sensors.BatteryVoltage", r.sensors.BatteryVoltage),
    KS_FI("sensors.chargingState", static_cast<int64_t>(r.sensors.chargingState)),
    KS_FI("sensors.Angle", r.sensors.Angle),
    KS_FI("sensors.AngleRate", r.sensors.AngleRate),
    KS_FI("netDistance", r.netDistance),
    KS_FI("netAngle", r.netAngle),
    KS_FD("accelAxes.x", r.accel.x),
    KS_FD("accelAxes.y", r.accel.y),
    KS_FD("accelAxes.z", r.accel.z),
    KS_FD("t", r.t_s),
    KS_FI("tick", r.tick),
    KS_FI("state", r.state),
    KS_FD("pose.x_m", r.pose.x_m),
    KS_FD("pose.y_m", r.pose.y_m),
    KS_FD("pose.yaw_rad", r.pose.yaw_rad),
    KS_FI("leftCmd_mm_s", r.leftCmd_mm_s),
    KS_FI("rightCmd_mm_s", r.rightCmd_mm_s),
};
#undef KS_FI
#undef KS_FD

constexpr int kFieldCount = static_cast<int>(sizeof(kFields) / sizeof(kFields[0]));
const char *const kIsSimulator = "isSimulator";

struct ConstDef {
    const char *name;
    ExprValue value;
};
const ConstDef kConstants[] = {
    {"true", ExprValue::ofInt(1)},
    {"false", ExprValue::ofInt(0)},
    {"DISCHARGING", ExprValue::ofInt(DISCHARGING)},
    {"DOCKING_CHARGED", ExprValue::ofInt(DOCKING_CHARGED)},
    {"DOCKING_CHARGING", ExprValue::ofInt(DOCKING_CHARGING)},
    {"ADAPTER_CHARGED", ExprValue::ofInt(ADAPTER_CHARGED)},
    {"ADAPTER_CHARGING", ExprValue::ofInt(ADAPTER_CHARGING)},
    {"M_PI", ExprValue::ofDouble(3.14159265358979323846)},
};
const char *const kFunctions[] = {"abs", "fabs"};

int fieldIndex(std::string_view name)
{
    for (int k = 0; k < kFieldCount; ++k)
        if (name == kFields[k].name)
            return k;
    return -1;
}

// ---------------------------------------------------------------------------------------------
// Lexer

enum class Tok { End, Int, Double, Ident, Op };

struct Token {
    Tok kind = Tok::End;
    std::string_view text;
    int column = 1;          // 1-based
    int64_t i = 0;
    double d = 0.0;
};

constexpr size_t kMaxTextLength = 8192;
constexpr int kMaxDepth = 200;

bool isIdentStart(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isIdentChar(char c) { return isIdentStart(c) || isDigit(c); }

std::string printable(std::string_view s)
{
    std::string out;
    for (char c : s) {
        auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u >= 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", u);
            out += buf;
        } else {
            out += c;
        }
    }
    return out;
}

std::string atColumn(int column) { return " at column " + std::to_string(column); }

class Lexer {
public:
    explicit Lexer(std::string_view text) : m_text(text) {}

    // Reads the next token; false and *error on a lexical error.
    bool next(Token *tok, ExprError *error)
    {
        while (m_pos < m_text.size() && (m_text[m_pos] == ' ' || m_text[m_pos] == '\t' ||
                                         m_text[m_pos] == '\n' || m_text[m_pos] == '\r'))
            ++m_pos;
        *tok = Token{};
        tok->column = static_cast<int>(m_pos) + 1;
        if (m_pos >= m_text.size()) {
            tok->kind = Tok::End;
            return true;
        }
        const size_t start = m_pos;
        const char c = m_text[m_pos];
        if (isDigit(c) || (c == '.' && m_pos + 1 < m_text.size() && isDigit(m_text[m_pos + 1])))
            return number(tok, error);
        if (isIdentStart(c)) {
            while (m_pos < m_text.size()) {
                while (m_pos < m_text.size() && isIdentChar(m_text[m_pos]))
                    ++m_pos;
                if (m_pos + 1 < m_text.size() && m_text[m_pos] == '.' && isIdentStart(m_text[m_pos + 1]))
                    ++m_pos;
                else
                    break;
            }
            tok->kind = Tok::Ident;
            tok->text = m_text.substr(start, m_pos - start);
            return true;
        }
        static const char *const kTwo[] = {"<<", ">>", "<=", ">=", "==", "!=", "&&", "||"};
        for (const char *op : kTwo) {
            if (m_text.substr(m_pos, 2) == op) {
                m_pos += 2;
                tok->kind = Tok::Op;
                tok->text = m_text.substr(start, 2);
                return true;
            }
        }
        if (std::strchr("!~-+*/%<>&^|?:(),", c) != nullptr && c != '\0') {
            ++m_pos;
            tok->kind = Tok::Op;
            tok->text = m_text.substr(start, 1);
            return true;
        }
        error->column = tok->column;
        if (c == '=')
            error->message = "'=' is an assignment" + atColumn(tok->column) + "; use '==' to compare";
        else
            error->message = "unexpected character '" + printable(m_text.substr(m_pos, 1)) + "'" +
                             atColumn(tok->column);
        return false;
    }

private:
    bool number(Token *tok, ExprError *error)
    {
        const size_t start = m_pos;
        bool isFloat = false;
        bool hex = false;
        if (m_text[m_pos] == '0' && m_pos + 1 < m_text.size() &&
            (m_text[m_pos + 1] == 'x' || m_text[m_pos + 1] == 'X')) {
            hex = true;
            m_pos += 2;
            while (m_pos < m_text.size() && std::isxdigit(static_cast<unsigned char>(m_text[m_pos])))
                ++m_pos;
        } else {
            while (m_pos < m_text.size() && isDigit(m_text[m_pos]))
                ++m_pos;
            if (m_pos < m_text.size() && m_text[m_pos] == '.') {
                isFloat = true;
                ++m_pos;
                while (m_pos < m_text.size() && isDigit(m_text[m_pos]))
                    ++m_pos;
            }
            if (m_pos < m_text.size() && (m_text[m_pos] == 'e' || m_text[m_pos] == 'E')) {
                size_t p = m_pos + 1;
                if (p < m_text.size() && (m_text[p] == '+' || m_text[p] == '-'))
                    ++p;
                if (p < m_text.size() && isDigit(m_text[p])) {
                    isFloat = true;
                    m_pos = p;
                    while (m_pos < m_text.size() && isDigit(m_text[m_pos]))
                        ++m_pos;
                }
            }
        }
        const std::string_view digits = m_text.substr(start, m_pos - start);
        // C suffixes: u/l for integers, f for floats (accepted and ignored).
        while (m_pos < m_text.size() && std::strchr(isFloat ? "fFlL" : "uUlL", m_text[m_pos]) &&
               m_text[m_pos] != '\0')
            ++m_pos;
        tok->text = m_text.substr(start, m_pos - start);
        if (m_pos < m_text.size() && (isIdentChar(m_text[m_pos]) || m_text[m_pos] == '.')) {
            error->column = tok->column;
            error->message = "malformed number '" +
                             printable(m_text.substr(start, m_pos - start + 1)) + "'" +
                             atColumn(tok->column);
            return false;
        }
        if (isFloat) {
            tok->kind = Tok::Double;
            auto res = std::from_chars(digits.data(), digits.data() + digits.size(), tok->d);
            if (res.ec == std::errc::result_out_of_range) {
                tok->d = std::numeric_limits<double>::infinity();
            } else if (res.ec != std::errc()) {
                error->column = tok->column;
                error->message = "malformed number '" + printable(digits) + "'" + atColumn(tok->column);
                return false;
            }
            return true;
        }
        tok->kind = Tok::Int;
        std::string_view body = hex ? digits.substr(2) : digits;
        uint64_t v = 0;
        auto res = std::from_chars(body.data(), body.data() + body.size(), v, hex ? 16 : 10);
        if (body.empty() || res.ec != std::errc() ||
            v > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
            error->column = tok->column;
            error->message = (body.empty() ? "malformed number '" : "integer literal too large '") +
                             printable(digits) + "'" + atColumn(tok->column);
            return false;
        }
        tok->i = static_cast<int64_t>(v);
        return true;
    }

    std::string_view m_text;
    size_t m_pos = 0;
};

} // namespace

// ---------------------------------------------------------------------------------------------
// The compiled program: a flat vector of typed nodes; children by index.

enum class Op : uint8_t {
    ConstI, ConstD, FieldI, FieldD, IsSim, VarI, VarD,
    ToD, ToI, NegI, NegD, NotI, NotD, BitNot,
    AddI, AddD, SubI, SubD, MulI, MulD, DivI, DivD, ModI, Shl, Shr,
    LtI, LtD, LeI, LeD, GtI, GtD, GeI, GeD, EqI, EqD, NeI, NeD,
    BitAnd, BitXor, BitOr, LAnd, LOr, CondI, CondD, AbsI, AbsD,
};

struct Node {
    Op op = Op::ConstI;
    ExprType type = ExprType::Int;
    int32_t a = -1, b = -1, c = -1;   // children
    int32_t begin = 0, end = 0;       // source span [begin, end), 0-based
    int32_t slot = -1;                // field index or variable slot
    int64_t i = 0;
    double d = 0.0;
};

struct Expr::Program {
    std::string text;
    std::vector<Node> nodes;
    int32_t root = -1;
    std::vector<std::string> stateNames;
    std::vector<VariableDecl> variables;
};

namespace {

// ---------------------------------------------------------------------------------------------
// Parser

std::string lowerCase(std::string_view s)
{
    std::string out(s);
    for (char &c : out)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

std::string_view lastSegment(std::string_view s)
{
    const size_t dot = s.rfind('.');
    return dot == std::string_view::npos ? s : s.substr(dot + 1);
}

class Parser {
public:
    Parser(std::string_view text, const ExprOptions &options, Expr::Program *program)
        : m_lexer(text), m_options(options), m_program(program)
    {
    }

    bool run(ExprError *error)
    {
        m_error = error;
        if (!advance())
            return false;
        if (m_tok.kind == Tok::End)
            return fail(1, "empty expression");
        const int32_t root = ternary();
        if (root < 0)
            return false;
        if (m_tok.kind != Tok::End)
            return fail(m_tok.column, "unexpected '" + printable(m_tok.text) + "'" +
                                          atColumn(m_tok.column) + "; expected an operator or the end");
        m_program->root = root;
        return true;
    }

private:
    bool fail(int column, std::string message)
    {
        if (m_error->message.empty()) {
            m_error->column = column;
            m_error->message = std::move(message);
        }
        return false;
    }

    bool advance()
    {
        m_prevEnd = m_tok.kind == Tok::End ? m_prevEnd
                                           : m_tok.column - 1 + static_cast<int>(m_tok.text.size());
        return m_lexer.next(&m_tok, m_error);
    }

    bool isOp(std::string_view op) const { return m_tok.kind == Tok::Op && m_tok.text == op; }

    int32_t add(Node node)
    {
        int depth = 1;
        for (int32_t child : {node.a, node.b, node.c})
            if (child >= 0)
                depth = std::max(depth, m_depth[static_cast<size_t>(child)] + 1);
        if (depth > kMaxDepth) {
            fail(node.begin + 1, "expression nested too deeply" + atColumn(node.begin + 1));
            return -1;
        }
        m_program->nodes.push_back(node);
        m_depth.push_back(depth);
        return static_cast<int32_t>(m_program->nodes.size() - 1);
    }

    Node &node(int32_t index) { return m_program->nodes[static_cast<size_t>(index)]; }
    ExprType typeOf(int32_t index) { return node(index).type; }

    int32_t convert(int32_t index, ExprType to)
    {
        if (index < 0 || typeOf(index) == to)
            return index;
        Node n;
        n.op = to == ExprType::Double ? Op::ToD : Op::ToI;
        n.type = to;
        n.a = index;
        n.begin = node(index).begin;
        n.end = node(index).end;
        return add(n);
    }

    // Precedence of a binary operator (higher binds tighter), 0 when the token is not one.
    int precedence() const
    {
        if (m_tok.kind != Tok::Op)
            return 0;
        static const struct { const char *op; int prec; } kTable[] = {
            {"||", 1}, {"&&", 2}, {"|", 3}, {"^", 4}, {"&", 5}, {"==", 6}, {"!=", 6},
            {"<", 7}, {"<=", 7}, {">", 7}, {">=", 7}, {"<<", 8}, {">>", 8},
            {"+", 9}, {"-", 9}, {"*", 10}, {"/", 10}, {"%", 10},
        };
        for (const auto &entry : kTable)
            if (m_tok.text == entry.op)
                return entry.prec;
        return 0;
    }

    bool enter(int column)
    {
        if (++m_nesting > kMaxDepth)
            return fail(column, "expression nested too deeply" + atColumn(column));
        return true;
    }

    int32_t ternary()
    {
        if (!enter(m_tok.column))
            return -1;
        int32_t cond = binary(1);
        if (cond >= 0 && isOp("?")) {
            const int qColumn = m_tok.column;
            if (!advance())
                return -1;
            int32_t yes = ternary();
            if (yes < 0)
                return -1;
            if (!isOp(":")) {
                fail(m_tok.column, "expected ':'" + atColumn(m_tok.column) + " for the '?' at column " +
                                       std::to_string(qColumn));
                return -1;
            }
            if (!advance())
                return -1;
            int32_t no = ternary();
            if (no < 0)
                return -1;
            const ExprType t = (typeOf(yes) == ExprType::Double || typeOf(no) == ExprType::Double)
                                   ? ExprType::Double : ExprType::Int;
            yes = convert(yes, t);
            no = convert(no, t);
            if (yes < 0 || no < 0)
                return -1;
            Node n;
            n.op = t == ExprType::Double ? Op::CondD : Op::CondI;
            n.type = t;
            n.a = cond;
            n.b = yes;
            n.c = no;
            n.begin = node(cond).begin;
            n.end = node(no).end;
            cond = add(n);
        }
        --m_nesting;
        return cond;
    }

    int32_t binary(int minPrec)
    {
        int32_t left = unary();
        while (left >= 0) {
            const int prec = precedence();
            if (prec == 0 || prec < minPrec)
                break;
            const std::string op(m_tok.text);
            const int opColumn = m_tok.column;
            if (!advance())
                return -1;
            const int32_t right = binary(prec + 1);
            if (right < 0)
                return -1;
            left = combine(op, opColumn, left, right);
        }
        return left;
    }

    int32_t combine(const std::string &op, int column, int32_t left, int32_t right)
    {
        Node n;
        n.begin = node(left).begin;
        n.end = node(right).end;
        n.type = ExprType::Int;
        if (op == "&&" || op == "||") {
            n.op = op == "&&" ? Op::LAnd : Op::LOr;
            n.a = left;
            n.b = right;
            return add(n);
        }
        const bool anyDouble = typeOf(left) == ExprType::Double || typeOf(right) == ExprType::Double;
        const bool intOnly = op == "%" || op == "<<" || op == ">>" || op == "&" || op == "^" || op == "|";
        if (intOnly && anyDouble) {
            fail(column, "operator '" + op + "'" + atColumn(column) +
                             " needs integer operands, as in C (use fmod() in C code for doubles)");
            return -1;
        }
        if (anyDouble) {
            left = convert(left, ExprType::Double);
            right = convert(right, ExprType::Double);
            if (left < 0 || right < 0)
                return -1;
        }
        n.a = left;
        n.b = right;
        const bool d = anyDouble;
        struct Entry { const char *op; Op i; Op dbl; bool arithmetic; };
        static const Entry kOps[] = {
            {"+", Op::AddI, Op::AddD, true},   {"-", Op::SubI, Op::SubD, true},
            {"*", Op::MulI, Op::MulD, true},   {"/", Op::DivI, Op::DivD, true},
            {"%", Op::ModI, Op::ModI, true},   {"<<", Op::Shl, Op::Shl, true},
            {">>", Op::Shr, Op::Shr, true},    {"&", Op::BitAnd, Op::BitAnd, true},
            {"^", Op::BitXor, Op::BitXor, true}, {"|", Op::BitOr, Op::BitOr, true},
            {"<", Op::LtI, Op::LtD, false},    {"<=", Op::LeI, Op::LeD, false},
            {">", Op::GtI, Op::GtD, false},    {">=", Op::GeI, Op::GeD, false},
            {"==", Op::EqI, Op::EqD, false},   {"!=", Op::NeI, Op::NeD, false},
        };
        for (const Entry &e : kOps) {
            if (op == e.op) {
                n.op = d ? e.dbl : e.i;
                n.type = (e.arithmetic && d) ? ExprType::Double : ExprType::Int;
                n.slot = column;   // column of the operator, for runtime errors
                return add(n);
            }
        }
        fail(column, "unknown operator '" + op + "'" + atColumn(column));
        return -1;
    }

    int32_t unary()
    {
        if (m_tok.kind == Tok::Op &&
            (m_tok.text == "!" || m_tok.text == "~" || m_tok.text == "-" || m_tok.text == "+")) {
            const std::string op(m_tok.text);
            const int column = m_tok.column;
            if (!enter(column) || !advance())
                return -1;
            const int32_t operand = unary();
            --m_nesting;
            if (operand < 0)
                return -1;
            if (op == "+")
                return operand;
            Node n;
            n.a = operand;
            n.begin = column - 1;
            n.end = node(operand).end;
            const bool d = typeOf(operand) == ExprType::Double;
            if (op == "!") {
                n.op = d ? Op::NotD : Op::NotI;
                n.type = ExprType::Int;
            } else if (op == "-") {
                n.op = d ? Op::NegD : Op::NegI;
                n.type = typeOf(operand);
            } else {
                if (d) {
                    fail(column, "operator '~'" + atColumn(column) + " needs an integer operand, as in C");
                    return -1;
                }
                n.op = Op::BitNot;
            }
            return add(n);
        }
        return primary();
    }

    int32_t primary()
    {
        const Token tok = m_tok;
        const int32_t begin = tok.column - 1;
        const int32_t end = begin + static_cast<int32_t>(tok.text.size());
        if (tok.kind == Tok::Int || tok.kind == Tok::Double) {
            if (!advance())
                return -1;
            Node n;
            n.op = tok.kind == Tok::Int ? Op::ConstI : Op::ConstD;
            n.type = tok.kind == Tok::Int ? ExprType::Int : ExprType::Double;
            n.i = tok.i;
            n.d = tok.d;
            n.begin = begin;
            n.end = end;
            return add(n);
        }
        if (isOp("(")) {
            if (!advance())
                return -1;
            const int32_t inner = ternary();
            if (inner < 0)
                return -1;
            if (!isOp(")")) {
                fail(m_tok.column, "expected ')'" + atColumn(m_tok.column) + " to close the '(' at column " +
                                       std::to_string(tok.column));
                return -1;
            }
            if (!advance())
                return -1;
            // Widen the span to include the parentheses (for conjuncts()).
            node(inner).begin = std::min(node(inner).begin, begin);
            node(inner).end = std::max(node(inner).end, m_prevEnd);
            return inner;
        }
        if (tok.kind == Tok::Ident) {
            if (!advance())
                return -1;
            if (isOp("("))
                return call(tok);
            return identifier(tok);
        }
        if (tok.kind == Tok::End)
            fail(tok.column, "expression ends early" + atColumn(tok.column) + "; expected a value");
        else
            fail(tok.column, "unexpected '" + printable(tok.text) + "'" + atColumn(tok.column) +
                                 "; expected a value");
        return -1;
    }

    int32_t call(const Token &name)
    {
        const bool isAbs = name.text == "abs";
        if (!isAbs && name.text != "fabs") {
            fail(name.column, "unknown function '" + std::string(name.text) + "'" + atColumn(name.column) +
                                  "; known functions: abs, fabs");
            return -1;
        }
        if (!advance())   // '('
            return -1;
        if (isOp(")")) {
            fail(m_tok.column, std::string(name.text) + "() needs one argument" + atColumn(name.column));
            return -1;
        }
        int32_t arg = ternary();
        if (arg < 0)
            return -1;
        if (isOp(",")) {
            fail(m_tok.column, std::string(name.text) + "() takes one argument" + atColumn(m_tok.column));
            return -1;
        }
        if (!isOp(")")) {
            fail(m_tok.column, "expected ')' after the argument of " + std::string(name.text) + "()" +
                                   atColumn(m_tok.column));
            return -1;
        }
        if (!advance())
            return -1;
        // C: abs() takes an int (a double argument is truncated), fabs() a double.
        arg = convert(arg, isAbs ? ExprType::Int : ExprType::Double);
        if (arg < 0)
            return -1;
        Node n;
        n.op = isAbs ? Op::AbsI : Op::AbsD;
        n.type = isAbs ? ExprType::Int : ExprType::Double;
        n.a = arg;
        n.begin = name.column - 1;
        n.end = m_prevEnd;
        return add(n);
    }

    int32_t identifier(const Token &tok)
    {
        const std::string_view name = tok.text;
        Node n;
        n.begin = tok.column - 1;
        n.end = n.begin + static_cast<int32_t>(name.size());
        for (const ConstDef &c : kConstants) {
            if (name == c.name) {
                n.op = c.value.type == ExprType::Int ? Op::ConstI : Op::ConstD;
                n.type = c.value.type;
                n.i = c.value.i;
                n.d = c.value.d;
                return add(n);
            }
        }
        for (size_t k = 0; k < m_options.stateNames.size(); ++k) {
            if (!m_options.stateNames[k].empty() && name == m_options.stateNames[k]) {
                n.op = Op::ConstI;
                n.i = static_cast<int64_t>(k);
                return add(n);
            }
        }
        for (size_t k = 0; k < m_options.variables.size(); ++k) {
            if (name == m_options.variables[k].name) {
                n.type = m_options.variables[k].type;
                n.op = n.type == ExprType::Int ? Op::VarI : Op::VarD;
                n.slot = static_cast<int32_t>(k);
                return add(n);
            }
        }
        if (name == kIsSimulator) {
            n.op = Op::IsSim;
            return add(n);
        }
        const int field = fieldIndex(name);
        if (field >= 0) {
            n.type = kFields[field].type;
            n.op = n.type == ExprType::Int ? Op::FieldI : Op::FieldD;
            n.slot = field;
            return add(n);
        }
        std::string message = (name.find('.') != std::string_view::npos ? "unknown field '"
                                                                         : "unknown identifier '") +
                              std::string(name) + "'" + atColumn(tok.column);
        const std::string suggestion = suggest(name);
        if (!suggestion.empty())
            message += "; did you mean " + suggestion + "?";
        else if (name.starts_with("sensors."))
            message += "; fields are spelled as in KobukiSensors_t, e.g. sensors.bumps_wheelDrops.bumpLeft";
        fail(tok.column, std::move(message));
        return -1;
    }

    std::string suggest(std::string_view name) const
    {
        if (name.size() > 80)
            return {};   // no field is that long; spare the edit-distance work
        std::vector<std::string> candidates = builtinNames();
        for (const std::string &s : m_options.stateNames)
            if (!s.empty())
                candidates.push_back(s);
        for (const VariableDecl &v : m_options.variables)
            candidates.push_back(v.name);
        // 1. Same last segment (sensors.bumpLeft -> sensors.bumps_wheelDrops.bumpLeft).
        const std::string leaf = lowerCase(lastSegment(name));
        for (const std::string &c : candidates)
            if (lowerCase(lastSegment(c)) == leaf && c != name)
                return c;
        // 2. Closest spelling, if close enough.
        std::string best;
        const int length = static_cast<int>(name.size());
        int bestDistance = std::max(1, length / 3) + 1;
        for (const std::string &c : candidates) {
            const int dist = json::editDistance(name, c);
            if (dist < bestDistance && dist < length) {
                bestDistance = dist;
                best = c;
            }
        }
        return best;
    }

    Lexer m_lexer;
    const ExprOptions &m_options;
    Expr::Program *m_program;
    ExprError *m_error = nullptr;
    Token m_tok;
    int m_prevEnd = 0;
    int m_nesting = 0;
    std::vector<int> m_depth;
};

// ---------------------------------------------------------------------------------------------
// Evaluator

struct EvalState {
    const Expr::Program &program;
    const ExprEnv &env;
    int errorColumn = 0;          // > 0 once a runtime fault happened
    const char *error = nullptr;
};

int64_t wrapAdd(int64_t a, int64_t b) { return static_cast<int64_t>(static_cast<uint64_t>(a) + static_cast<uint64_t>(b)); }
int64_t wrapSub(int64_t a, int64_t b) { return static_cast<int64_t>(static_cast<uint64_t>(a) - static_cast<uint64_t>(b)); }
int64_t wrapMul(int64_t a, int64_t b) { return static_cast<int64_t>(static_cast<uint64_t>(a) * static_cast<uint64_t>(b)); }

int64_t doubleToInt(double v)
{
    // C leaves out-of-range conversions undefined; we saturate (NaN reads 0).
    if (std::isnan(v))
        return 0;
    if (v >= 9.2233720368547758e18)
        return std::numeric_limits<int64_t>::max();
    if (v <= -9.2233720368547758e18)
        return std::numeric_limits<int64_t>::min();
    return static_cast<int64_t>(v);
}

double evalD(EvalState &s, int32_t index);

int64_t evalI(EvalState &s, int32_t index)
{
    const Node &n = s.program.nodes[static_cast<size_t>(index)];
    switch (n.op) {
    case Op::ConstI: return n.i;
    case Op::FieldI: return kFields[n.slot].getInt(*s.env.row);
    case Op::IsSim: return s.env.isSimulator ? 1 : 0;
    case Op::VarI: {
        const auto slot = static_cast<size_t>(n.slot);
        return slot < s.env.variables.size() ? doubleToInt(s.env.variables[slot]) : 0;
    }
    case Op::ToI: return doubleToInt(evalD(s, n.a));
    case Op::NegI: return wrapSub(0, evalI(s, n.a));
    case Op::NotI: return evalI(s, n.a) == 0;
    case Op::NotD: return evalD(s, n.a) == 0.0;
    case Op::BitNot: return ~evalI(s, n.a);
    case Op::AddI: return wrapAdd(evalI(s, n.a), evalI(s, n.b));
    case Op::SubI: return wrapSub(evalI(s, n.a), evalI(s, n.b));
    case Op::MulI: return wrapMul(evalI(s, n.a), evalI(s, n.b));
    case Op::DivI:
    case Op::ModI: {
        const int64_t a = evalI(s, n.a);
        const int64_t b = evalI(s, n.b);
        if (b == 0) {
            if (s.errorColumn == 0) {
                s.errorColumn = n.slot;
                s.error = n.op == Op::DivI ? "integer division by zero" : "integer remainder by zero";
            }
            return 0;
        }
        if (a == std::numeric_limits<int64_t>::min() && b == -1)
            return n.op == Op::DivI ? a : 0;
        return n.op == Op::DivI ? a / b : a % b;
    }
    case Op::Shl:
    case Op::Shr: {
        const int64_t a = evalI(s, n.a);
        const int64_t b = evalI(s, n.b);
        if (b < 0 || b >= 64) {
            if (s.errorColumn == 0) {
                s.errorColumn = n.slot;
                s.error = "shift count out of range (0..63)";
            }
            return 0;
        }
        if (n.op == Op::Shl)
            return static_cast<int64_t>(static_cast<uint64_t>(a) << b);
        return a >> b;   // arithmetic shift (implementation-defined in C, arithmetic in gcc/clang)
    }
    case Op::LtI: return evalI(s, n.a) < evalI(s, n.b);
    case Op::LtD: return evalD(s, n.a) < evalD(s, n.b);
    case Op::LeI: return evalI(s, n.a) <= evalI(s, n.b);
    case Op::LeD: return evalD(s, n.a) <= evalD(s, n.b);
    case Op::GtI: return evalI(s, n.a) > evalI(s, n.b);
    case Op::GtD: return evalD(s, n.a) > evalD(s, n.b);
    case Op::GeI: return evalI(s, n.a) >= evalI(s, n.b);
    case Op::GeD: return evalD(s, n.a) >= evalD(s, n.b);
    case Op::EqI: return evalI(s, n.a) == evalI(s, n.b);
    case Op::EqD: return evalD(s, n.a) == evalD(s, n.b);
    case Op::NeI: return evalI(s, n.a) != evalI(s, n.b);
    case Op::NeD: return evalD(s, n.a) != evalD(s, n.b);
    case Op::BitAnd: return evalI(s, n.a) & evalI(s, n.b);
    case Op::BitXor: return evalI(s, n.a) ^ evalI(s, n.b);
    case Op::BitOr: return evalI(s, n.a) | evalI(s, n.b);
    case Op::LAnd: {
        const Node &a = s.program.nodes[static_cast<size_t>(n.a)];
        const bool left = a.type == ExprType::Int ? evalI(s, n.a) != 0 : evalD(s, n.a) != 0.0;
        if (!left)
            return 0;
        const Node &b = s.program.nodes[static_cast<size_t>(n.b)];
        return b.type == ExprType::Int ? evalI(s, n.b) != 0 : evalD(s, n.b) != 0.0;
    }
    case Op::LOr: {
        const Node &a = s.program.nodes[static_cast<size_t>(n.a)];
        const bool left = a.type == ExprType::Int ? evalI(s, n.a) != 0 : evalD(s, n.a) != 0.0;
        if (left)
            return 1;
        const Node &b = s.program.nodes[static_cast<size_t>(n.b)];
        return b.type == ExprType::Int ? evalI(s, n.b) != 0 : evalD(s, n.b) != 0.0;
    }
    case Op::CondI: {
        const Node &c = s.program.nodes[static_cast<size_t>(n.a)];
        const bool cond = c.type == ExprType::Int ? evalI(s, n.a) != 0 : evalD(s, n.a) != 0.0;
        return evalI(s, cond ? n.b : n.c);
    }
    case Op::AbsI: {
        const int64_t v = evalI(s, n.a);
        return v < 0 ? wrapSub(0, v) : v;
    }
    default:
        // Our bug: a double node read as int (the parser types every node).
        return doubleToInt(evalD(s, index));
    }
}

double evalD(EvalState &s, int32_t index)
{
    const Node &n = s.program.nodes[static_cast<size_t>(index)];
    switch (n.op) {
    case Op::ConstD: return n.d;
    case Op::FieldD: return kFields[n.slot].getDouble(*s.env.row);
    case Op::VarD: {
        const auto slot = static_cast<size_t>(n.slot);
        return slot < s.env.variables.size() ? s.env.variables[slot] : 0.0;
    }
    case Op::ToD: return static_cast<double>(evalI(s, n.a));
    case Op::NegD: return -evalD(s, n.a);
    case Op::AddD: return evalD(s, n.a) + evalD(s, n.b);
    case Op::SubD: return evalD(s, n.a) - evalD(s, n.b);
    case Op::MulD: return evalD(s, n.a) * evalD(s, n.b);
    case Op::DivD: return evalD(s, n.a) / evalD(s, n.b);   // IEEE: inf/nan, as in C
    case Op::CondD: {
        const Node &c = s.program.nodes[static_cast<size_t>(n.a)];
        const bool cond = c.type == ExprType::Int ? evalI(s, n.a) != 0 : evalD(s, n.a) != 0.0;
        return evalD(s, cond ? n.b : n.c);
    }
    case Op::AbsD: return std::fabs(evalD(s, n.a));
    default: return static_cast<double>(evalI(s, index));
    }
}

ExprValue evalNode(EvalState &s, int32_t index)
{
    const Node &n = s.program.nodes[static_cast<size_t>(index)];
    return n.type == ExprType::Int ? ExprValue::ofInt(evalI(s, index))
                                   : ExprValue::ofDouble(evalD(s, index));
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Public API

std::string ExprValue::format() const
{
    if (type == ExprType::Int)
        return std::to_string(i);
    if (std::isnan(d))
        return "nan";
    if (std::isinf(d))
        return d > 0 ? "inf" : "-inf";
    char buf[64];
    auto res = std::to_chars(buf, buf + sizeof buf, d, std::chars_format::general, 6);
    std::string out(buf, res.ptr);
    if (out.find_first_of(".e") == std::string::npos)
        out += ".0";   // mark it as a double
    return out;
}

Expr::Expr(std::shared_ptr<const Program> program) : m_program(std::move(program)) {}

std::optional<Expr> Expr::compile(std::string_view text, const ExprOptions &options, ExprError *error)
{
    ExprError local;
    ExprError *err = error ? error : &local;
    *err = ExprError{};
    if (text.size() > kMaxTextLength) {
        err->column = static_cast<int>(kMaxTextLength);
        err->message = "expression longer than " + std::to_string(kMaxTextLength) + " characters";
        return std::nullopt;
    }
    auto program = std::make_shared<Program>();
    program->text = std::string(text);
    program->stateNames = options.stateNames;
    program->variables = options.variables;
    // The parser keeps string_views into program->text, which stays put from here on.
    Parser parser(program->text, options, program.get());
    if (!parser.run(err))
        return std::nullopt;
    return Expr(std::move(program));
}

ExprResult Expr::evaluate(const ExprEnv &env) const
{
    ExprResult result;
    if (env.row == nullptr) {
        result.ok = false;
        result.error = "no trace row to evaluate on";
        return result;
    }
    EvalState s{*m_program, env};
    result.value = evalNode(s, m_program->root);
    if (s.errorColumn > 0) {
        result.ok = false;
        result.error = std::string(s.error) + atColumn(s.errorColumn);
    }
    return result;
}

bool Expr::holds(const ExprEnv &env) const
{
    if (env.row == nullptr)
        return false;
    EvalState s{*m_program, env};
    const Node &root = m_program->nodes[static_cast<size_t>(m_program->root)];
    const bool value = root.type == ExprType::Int ? evalI(s, m_program->root) != 0
                                                  : evalD(s, m_program->root) != 0.0;
    return value && s.errorColumn == 0;
}

std::vector<ExprBinding> Expr::bindings(const ExprEnv &env) const
{
    std::vector<ExprBinding> out;
    if (env.row == nullptr)
        return out;
    EvalState s{*m_program, env};
    for (size_t k = 0; k < m_program->nodes.size(); ++k) {
        const Node &n = m_program->nodes[k];
        if (n.op != Op::FieldI && n.op != Op::FieldD && n.op != Op::IsSim && n.op != Op::VarI &&
            n.op != Op::VarD)
            continue;
        const std::string name = n.op == Op::IsSim ? std::string(kIsSimulator)
                                 : (n.op == Op::VarI || n.op == Op::VarD)
                                     ? m_program->variables[static_cast<size_t>(n.slot)].name
                                     : std::string(kFields[n.slot].name);
        if (std::any_of(out.begin(), out.end(), [&](const ExprBinding &b) { return b.name == name; }))
            continue;
        const ExprValue v = evalNode(s, static_cast<int32_t>(k));
        std::string text = v.format();
        if (n.op == Op::FieldI && std::string_view(kFields[n.slot].name) == "state")
            text = stateName(static_cast<int32_t>(v.i), m_program->stateNames);
        out.push_back({name, text});
    }
    return out;
}

const std::string &Expr::text() const { return m_program->text; }

ExprType Expr::type() const { return m_program->nodes[static_cast<size_t>(m_program->root)].type; }

std::vector<std::string> Expr::conjuncts() const
{
    std::vector<std::string> out;
    std::vector<int32_t> stack{m_program->root};
    while (!stack.empty()) {
        const int32_t index = stack.back();
        stack.pop_back();
        const Node &n = m_program->nodes[static_cast<size_t>(index)];
        if (n.op == Op::LAnd) {
            stack.push_back(n.b);   // left first
            stack.push_back(n.a);
            continue;
        }
        std::string part = m_program->text.substr(static_cast<size_t>(n.begin),
                                                  static_cast<size_t>(n.end - n.begin));
        out.push_back(std::move(part));
    }
    return out;
}

std::vector<FieldValue> rowFields(const TraceRow &row, bool isSimulator)
{
    std::vector<FieldValue> out;
    out.reserve(kFieldCount + 1);
    for (const FieldDef &f : kFields) {
        const ExprValue v = f.type == ExprType::Int ? ExprValue::ofInt(f.getInt(row))
                                                    : ExprValue::ofDouble(f.getDouble(row));
        out.push_back({f.name, v.format()});
        if (std::string_view(f.name) == "accelAxes.z")
            out.push_back({kIsSimulator, isSimulator ? "1" : "0"});
    }
    return out;
}

std::vector<std::string> builtinNames()
{
    std::vector<std::string> out;
    for (const FieldDef &f : kFields)
        out.emplace_back(f.name);
    out.emplace_back(kIsSimulator);
    for (const ConstDef &c : kConstants)
        out.emplace_back(c.name);
    for (const char *f : kFunctions)
        out.emplace_back(f);
    return out;
}

std::string stateName(int32_t id, const std::vector<std::string> &names)
{
    if (id < 0)
        return "unknown";
    if (static_cast<size_t>(id) < names.size() && !names[static_cast<size_t>(id)].empty())
        return names[static_cast<size_t>(id)];
    return std::to_string(id);
}

} // namespace ks::sim::debug
