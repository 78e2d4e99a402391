// test_json.cpp - the strict JSON reader: values with positions, and errors with line and column.
#include <gtest/gtest.h>

#include "ks/sim/json.h"

using namespace ks::sim;

namespace {

json::ParseError failure(const std::string &text)
{
    json::ParseError e;
    EXPECT_FALSE(json::parse(text, &e).has_value()) << "should not parse: " << text;
    return e;
}

} // namespace

TEST(Json, ValuesKeepTheirLineAndColumn)
{
    const std::string text = "{\n  \"a\": [1, 2.5e1, -0.5],\n  \"b\": {\"c\": \"x\\u00e9\"}, \"d\": null\n}";
    json::ParseError e;
    const auto v = json::parse(text, &e);
    ASSERT_TRUE(v.has_value()) << e.message;
    const json::Value *a = v->find("a");
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->line, 2);
    EXPECT_EQ(a->column, 8);
    EXPECT_EQ(a->items[1].number, 25.0);
    EXPECT_EQ(a->items[2].column, 19);
    EXPECT_EQ(v->find("b")->find("c")->string, "x\xc3\xa9");
    EXPECT_EQ(v->find("d")->type, json::Type::Null);
    EXPECT_EQ(v->members[1].line, 3) << "keys keep their own position";
}

TEST(Json, SyntaxErrorsNameLineAndColumn)
{
    json::ParseError e = failure("{\n  \"a\": 1,\n  \"b\": 2,\n}");
    EXPECT_EQ(e.line, 4);
    EXPECT_EQ(e.column, 1);
    EXPECT_NE(e.message.find("trailing comma"), std::string::npos) << e.message;

    e = failure("{\"a\": [1 2]}");
    EXPECT_EQ(e.line, 1);
    EXPECT_EQ(e.column, 10);
    EXPECT_NE(e.message.find("expected ','"), std::string::npos) << e.message;

    e = failure("{\"a\": 1, \"a\": 2}");
    EXPECT_NE(e.message.find("duplicate key"), std::string::npos) << e.message;
    EXPECT_EQ(e.column, 10);

    e = failure("{\"a\": 'x'}");
    EXPECT_NE(e.message.find("double quotes"), std::string::npos);
    e = failure("{\"a\": 1} // note");
    EXPECT_NE(e.message.find("after the end"), std::string::npos);
    e = failure("{\"a\": 01}");
    EXPECT_NE(e.message.find("leading zeros"), std::string::npos);
    e = failure("{\"a\": 1e999}");
    EXPECT_NE(e.message.find("out of range"), std::string::npos);
    e = failure("\"abc");
    EXPECT_NE(e.message.find("unterminated"), std::string::npos);
    e = failure("");
    EXPECT_NE(e.message.find("end of the file"), std::string::npos);
}

TEST(Json, DeepNestingIsAnErrorNotACrash)
{
    const std::string deep(100000, '[');
    json::ParseError e = failure(deep);
    EXPECT_NE(e.message.find("nesting"), std::string::npos);
}

TEST(Json, NumbersRoundTripThroughFormatNumber)
{
    for (double d : {0.0, 1.0, -2.5, 0.1, 1e-7, 123456.789, 3.14159265358979}) {
        json::ParseError e;
        const auto v = json::parse(json::formatNumber(d), &e);
        ASSERT_TRUE(v.has_value());
        EXPECT_EQ(v->number, d) << json::formatNumber(d);
    }
    EXPECT_EQ(json::formatNumber(-0.0), "0");
    EXPECT_EQ(json::quote("a\"b\n"), "\"a\\\"b\\n\"");
}

TEST(Json, NearestSuggestsPlausibleTypos)
{
    EXPECT_EQ(json::nearest("obstacels", {"obstacles", "holes", "ramps"}), "obstacles");
    EXPECT_EQ(json::nearest("radious", {"radius", "size"}), "radius");
    EXPECT_EQ(json::nearest("banana", {"radius", "size"}), "");
    EXPECT_EQ(json::nearest("yaw", {"x", "y", "yaw_deg"}), "yaw_deg") << "a missing unit suffix";
}
