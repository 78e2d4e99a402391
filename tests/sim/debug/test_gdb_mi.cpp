// gdb/MI output parser: records, escaped c-strings, tuples and lists, malformed lines.
#include <gtest/gtest.h>

#include "ks/sim/debug/gdb_mi.h"

using namespace ks::sim::debug;

namespace {

MiRecord parsed(std::string_view line)
{
    std::string error;
    auto r = parseMiLine(line, &error);
    EXPECT_TRUE(r) << "'" << line << "' should parse: " << error;
    return r.value_or(MiRecord{});
}

TEST(MiParser, AResultRecordKeepsItsTokenClassAndResults)
{
    const MiRecord r = parsed("12^done,value=\"42\"");
    EXPECT_EQ(r.type, MiRecord::Type::Result);
    ASSERT_TRUE(r.token);
    EXPECT_EQ(*r.token, 12u);
    EXPECT_EQ(r.klass, "done");
    EXPECT_EQ(r.results.str("value"), "42");
    const MiRecord e = parsed("^error,msg=\"No symbol \\\"foo\\\" in current context.\"");
    EXPECT_FALSE(e.token) << "a record without a token has none";
    EXPECT_EQ(e.klass, "error");
    EXPECT_EQ(e.results.str("msg"), "No symbol \"foo\" in current context.");
}

TEST(MiParser, AStopRecordGivesTheFrameAsANestedTuple)
{
    const MiRecord r = parsed(
        "*stopped,reason=\"breakpoint-hit\",disp=\"keep\",bkptno=\"1\",frame={addr=\"0x00007f\","
        "func=\"KobukiNavigationStatechart\",args=[{name=\"maxWheelSpeed\",value=\"500\"},"
        "{name=\"netDistance\",value=\"251\"}],file=\"/home/s/ctl.c\",fullname=\"/home/s/ctl.c\","
        "line=\"81\",arch=\"i386:x86-64\"},thread-id=\"1\",stopped-threads=\"all\",core=\"0\"");
    EXPECT_EQ(r.type, MiRecord::Type::ExecAsync);
    EXPECT_EQ(r.klass, "stopped");
    EXPECT_EQ(r.results.str("reason"), "breakpoint-hit");
    const MiValue *frame = r.results.get("frame");
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->kind, MiValue::Kind::Tuple);
    EXPECT_EQ(frame->str("fullname"), "/home/s/ctl.c");
    EXPECT_EQ(frame->str("line"), "81");
    const MiValue *args = frame->get("args");
    ASSERT_TRUE(args);
    ASSERT_EQ(args->kind, MiValue::Kind::List);
    ASSERT_EQ(args->items.size(), 2u) << "a list of tuples holds values";
    EXPECT_EQ(args->items[1].str("name"), "netDistance");
    EXPECT_EQ(args->items[1].str("value"), "251");
}

TEST(MiParser, ListsOfResultsAndEmptyContainersParse)
{
    const MiRecord r = parsed("^done,stack=[frame={level=\"0\",func=\"f\"},frame={level=\"1\",func=\"g\"}],"
                              "empty={},none=[]");
    const MiValue *stack = r.results.get("stack");
    ASSERT_TRUE(stack);
    ASSERT_EQ(stack->fields.size(), 2u) << "a list of results keeps its names";
    EXPECT_EQ(stack->fields[0].name, "frame");
    EXPECT_EQ(stack->fields[1].value.str("func"), "g");
    EXPECT_EQ(r.results.get("empty")->kind, MiValue::Kind::Tuple);
    EXPECT_TRUE(r.results.get("none")->items.empty());
    const MiRecord s = parsed("^done,names=[\"a\",\"b\"]");
    ASSERT_EQ(s.results.get("names")->items.size(), 2u);
    EXPECT_EQ(s.results.get("names")->items[1].text, "b");
}

TEST(MiParser, StreamRecordsUnescapeNewlinesTabsQuotesAndOctal)
{
    const MiRecord c = parsed("~\"Breakpoint 1 at 0x1139: file \\\"a b.c\\\", line 5.\\n\"");
    EXPECT_EQ(c.type, MiRecord::Type::ConsoleStream);
    EXPECT_EQ(c.results.text, "Breakpoint 1 at 0x1139: file \"a b.c\", line 5.\n");
    EXPECT_EQ(parsed("@\"tab\\there\\\\\"").results.text, "tab\there\\");
    EXPECT_EQ(parsed("&\"\\303\\251t\\303\\251\"").results.text, "\xc3\xa9t\xc3\xa9") << "octal escapes are bytes (UTF-8 here)";
    EXPECT_EQ(parsed("&\"warning\"").type, MiRecord::Type::LogStream);
}

TEST(MiParser, NotifyStatusAndPromptRecordsAreRecognised)
{
    const MiRecord n = parsed("=breakpoint-modified,bkpt={number=\"2\",times=\"3\",line=\"40\"}");
    EXPECT_EQ(n.type, MiRecord::Type::NotifyAsync);
    EXPECT_EQ(n.klass, "breakpoint-modified");
    EXPECT_EQ(n.results.get("bkpt")->str("times"), "3");
    EXPECT_EQ(parsed("+download,section=\".text\"").type, MiRecord::Type::StatusAsync);
    EXPECT_EQ(parsed("(gdb) ").type, MiRecord::Type::Prompt);
    EXPECT_EQ(parsed("*running,thread-id=\"all\"").klass, "running");
}

TEST(MiParser, MalformedLinesAreRejectedWithAReasonNotACrash)
{
    for (const char *bad : {"", "12", "^", "^done,", "^done,x", "^done,x=", "^done,x=\"open", "^done,x={a=\"1\"",
                            "^done,x=[\"1\"", "~\"text\" trailing", "#what", "^done,x=\"1\"garbage",
                            "99999999999999999999999^done"}) {
        std::string error;
        EXPECT_FALSE(parseMiLine(bad, &error)) << "'" << bad << "' should be rejected";
        EXPECT_FALSE(error.empty()) << "'" << bad << "' should say why";
    }
    std::string deep = "^done,x=";
    for (int k = 0; k < 200; ++k)
        deep += "[";
    EXPECT_FALSE(parseMiLine(deep)) << "deep nesting is refused, not a stack overflow";
}

TEST(MiParser, QuotingAnArgumentEscapesQuotesBackslashesAndNewlines)
{
    EXPECT_EQ(miQuote("/home/s/my \"ctl\".c:12"), "\"/home/s/my \\\"ctl\\\".c:12\"");
    EXPECT_EQ(miQuote("a\\b\nc"), "\"a\\\\b\\nc\"");
    const MiRecord back = parsed("~" + miQuote("round \"trip\"\\\n"));
    EXPECT_EQ(back.results.text, "round \"trip\"\\\n");
}

TEST(MiParser, AStopDescribesItselfForTheStatusBar)
{
    GdbStop s;
    s.reason = "breakpoint-hit";
    s.breakpoint = 1;
    s.file = "/home/s/ctl.c";
    s.line = 42;
    EXPECT_EQ(s.describe(), "stopped at /home/s/ctl.c:42 (breakpoint 1)");
    s.reason = "end-stepping-range";
    EXPECT_EQ(s.describe(), "stopped at /home/s/ctl.c:42 (step)");
}

} // namespace
