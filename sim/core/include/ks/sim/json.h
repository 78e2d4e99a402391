// json.h - a small strict JSON reader that keeps line/column for every value, plus a field reader
// that turns schema mistakes into Diagnostics (worlds, suites). nlohmann::json keeps no positions.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ks/sim/diagnostic.h"

namespace ks::sim::json {

enum class Type { Null, Bool, Number, String, Array, Object };

/** Name of a type as error messages print it ("a number", "an object"). */
const char *typeName(Type type);

struct Member;

/** One parsed JSON value with the 1-based line and column where it starts. */
struct Value {
    Type type = Type::Null;
    int line = 0;
    int column = 0;
    bool boolean = false;
    double number = 0.0;
    std::string string;
    std::vector<Value> items;        ///< Array
    std::vector<Member> members;     ///< Object, in file order (duplicate keys are a parse error)

    bool isNumber() const { return type == Type::Number; }
    bool isString() const { return type == Type::String; }
    bool isArray() const { return type == Type::Array; }
    bool isObject() const { return type == Type::Object; }
    /** The member with this key, or nullptr (objects only). */
    const Value *find(std::string_view key) const;
};

/** An object member: key, the key's position, and the value. */
struct Member {
    std::string key;
    int line = 0;
    int column = 0;
    Value value;
};

/** Where and why parsing failed. */
struct ParseError {
    int line = 0;
    int column = 0;
    std::string message;
};

/**
 * Parses strict RFC 8259 JSON (no comments, no trailing commas, no duplicate keys, finite
 * numbers, nesting at most 64 deep). Returns nullopt and fills error on failure.
 */
std::optional<Value> parse(std::string_view text, ParseError *error);

/** Writes a double so that reading it back gives the same bits (shortest form, "1", "0.25"). */
std::string formatNumber(double value);

/** Quotes and escapes a string for JSON output. */
std::string quote(std::string_view text);

/** Levenshtein distance, for "did you mean" hints. */
int editDistance(std::string_view a, std::string_view b);

/** The nearest of `candidates` to `key` if it is close enough to be a plausible typo, else "". */
std::string nearest(std::string_view key, const std::vector<std::string> &candidates);

/** Shared state of one document's schema reading: file name and the diagnostics so far. */
struct ReadContext {
    std::string file;
    Diagnostics *diagnostics = nullptr;
    int errors = 0;

    /** Appends an error at the value's position naming the field path. */
    void error(const Value &at, const std::string &field, const std::string &message,
               const std::string &hint = {});
};

/**
 * Reads the members of one object against a schema: each accessor marks its key as known;
 * finish() reports every unknown key with a hint naming the nearest valid key.
 * Paths are JSON paths ("obstacles[2].size"). A missing required field is reported at the object.
 */
class ObjectReader {
public:
    ObjectReader(const Value &object, std::string path, ReadContext &ctx);

    /** True when the object was really an object (otherwise an error was reported). */
    bool ok() const { return m_ok; }
    /** The object being read. */
    const Value &object() const { return m_object; }
    const std::string &path() const { return m_path; }
    /** Path of a member ("obstacles[2].size"). */
    std::string fieldPath(std::string_view key) const;

    /** The member value, or nullptr (then, if required, reports "missing required field"). */
    const Value *get(std::string_view key, bool required);

    bool number(std::string_view key, double &out, bool required = false);
    /** A number > 0. */
    bool positive(std::string_view key, double &out, bool required = false);
    /** A number >= 0. */
    bool nonNegative(std::string_view key, double &out, bool required = false);
    bool integer(std::string_view key, int64_t &out, int64_t min, int64_t max, bool required = false);
    bool boolean(std::string_view key, bool &out, bool required = false);
    bool string(std::string_view key, std::string &out, bool required = false);
    /** A string that must be one of `choices`; returns its index via out. */
    bool choice(std::string_view key, const std::vector<std::string> &choices, int &out,
                bool required = false);

    /** Reports unknown keys (with the nearest known key as a hint). Call once at the end. */
    void finish();

private:
    const Value &m_object;
    std::string m_path;
    ReadContext &m_ctx;
    bool m_ok = false;
    std::vector<std::string> m_known;
};

} // namespace ks::sim::json
