// Settings described once (config/fields.hpp): one table reads a struct from a file, validates it
// and lists it for a record, with the same message shape on both paths; enum string tables;
// lists of names read from an array or a comma-separated string.
#include <gtest/gtest.h>

#include <limits>
#include <map>

#include "armtune/config/config.hpp"
#include "armtune/config/fields.hpp"

using namespace armtune;

namespace {

enum class Edge { clamp, reflect };
constexpr EnumName<Edge> kEdges[] = {{Edge::clamp, "clamp"}, {Edge::reflect, "reflect"}};

struct Common {
  std::size_t size = 5;
  bool early = true;
};

struct Fit {
  double lo = -5.0, hi = 5.0;
};

struct Toy : Common {
  double lo = 0.1, hi = 0.3;
  Edge edge = Edge::clamp;
  std::size_t cap = std::numeric_limits<std::size_t>::max();
  long seed = 7;
  std::vector<std::string> names = {"a"};
  Fit fit;
};

const FieldTable<Common>& common_fields() {
  static const FieldTable<Common> t("toy", {integer_field("size", &Common::size, 2, 100, "items"),
                                            flag_field("early", &Common::early, "stop early").from_parent()});
  return t;
}

std::string canonical(const std::string& name) { return name == "alias_b" ? "b" : name; }

const FieldTable<Toy>& toy_fields() {
  static const FieldTable<Toy> t = [] {
    FieldTable<Toy> table("toy",
                          {number_field("lo", &Toy::lo, Range::open(0, 1), "lower"),
                           number_field("hi", &Toy::hi, Range::open_closed(0, 1), "upper"),
                           enum_field("edge", &Toy::edge, kEdges, "edge rule"),
                           integer_field("cap", &Toy::cap, 1, 1000, "cap")
                               .absent_means(FieldValue(std::uint64_t{std::numeric_limits<std::size_t>::max()})),
                           integer_field("seed", &Toy::seed, 0, 99, "seed").optional().record_as("seed_base"),
                           names_field("names", &Toy::names, {"a", "b", "c", "alias_b"}, "names", canonical)},
                          {{"lo", "hi", true}});
    table.include(common_fields());
    FieldTable<Fit> fit("fit",
                        {number_field("exp_lo", &Fit::lo, Range::any(), "lower exponent"),
                         number_field("exp_hi", &Fit::hi, Range::any(), "upper exponent")},
                        {{"exp_lo", "exp_hi", true}});
    table.embed(&Toy::fit, fit);
    return table;
  }();
  return t;
}

std::string read_error(const std::string& text, bool with_parent = true) {
  auto doc = ConfigDoc::parse(text, "toy.toml");
  Toy toy;
  const ConfigNode root = doc->root();
  try {
    toy_fields().read(root.child("toy"), toy, with_parent ? &root : nullptr);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kGood =
    "early = false\n[toy]\nlo = 0.2\nhi = 0.9\nedge = \"reflect\"\nsize = 9\nnames = [\"a\", \"alias_b\"]\n"
    "exp_lo = -2.0\nexp_hi = 3.0\n";

}  // namespace

TEST(ConfigFields, OneTableReadsValidatesAndRecords) {
  auto doc = ConfigDoc::parse(kGood, "toy.toml");
  Toy toy;
  toy.seed = 42;  // optional and absent: kept
  const ConfigNode root = doc->root();
  toy_fields().read(root.child("toy"), toy, &root);
  EXPECT_NO_THROW(doc->check_unknown());
  EXPECT_EQ(toy.lo, 0.2);
  EXPECT_EQ(toy.hi, 0.9);
  EXPECT_EQ(toy.edge, Edge::reflect);
  EXPECT_EQ(toy.size, 9u);
  EXPECT_FALSE(toy.early);  // from the enclosing table
  EXPECT_EQ(toy.seed, 42);
  EXPECT_EQ(toy.cap, std::numeric_limits<std::size_t>::max());  // absent: off
  EXPECT_EQ(toy.names, (std::vector<std::string>{"a", "b"}));   // alias mapped
  EXPECT_EQ(toy.fit.lo, -2.0);
  EXPECT_NO_THROW(toy_fields().validate(toy));

  std::map<std::string, FieldValue> rec;
  toy_fields().for_each_value(toy, [&](const std::string& k, const FieldValue& v) { rec[k] = v; });
  EXPECT_EQ(rec.size(), 10u);
  EXPECT_EQ(std::get<std::string>(rec.at("edge")), "reflect");
  EXPECT_TRUE(std::holds_alternative<std::monostate>(rec.at("cap")));  // off: null
  EXPECT_EQ(std::get<std::int64_t>(rec.at("seed_base")), 42);
  EXPECT_EQ(std::get<std::uint64_t>(rec.at("size")), 9u);
  EXPECT_EQ(describe_value(rec.at("names")), "[\"a\", \"b\"]");
}

TEST(ConfigFields, ReaderAndValidateGiveTheSameMessage) {
  EXPECT_EQ(read_error("[toy]\nlo = 1.5\n"), "toy.toml: toy.lo = 1.5: must be in (0, 1)");
  Toy toy;
  toy.lo = 1.5;
  try {
    toy_fields().validate(toy);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "toy.lo = 1.5: must be in (0, 1)");
  }
  toy = Toy{};
  toy.size = 1;
  EXPECT_THROW(toy_fields().validate(toy), std::invalid_argument);
  toy = Toy{};
  toy.lo = 0.5;  // > hi = 0.3
  try {
    toy_fields().validate(toy);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "toy.hi = 0.3: must be > toy.lo = 0.5");
  }
  toy = Toy{};
  toy.fit.lo = 6.0;  // embedded table's order
  EXPECT_THROW(toy_fields().validate(toy), std::invalid_argument);
  toy = Toy{};
  toy.names = {"a", "a"};
  EXPECT_THROW(toy_fields().validate(toy), std::invalid_argument);
  toy = Toy{};
  toy.edge = static_cast<Edge>(9);
  EXPECT_THROW(toy_fields().validate(toy), std::invalid_argument);
}

TEST(ConfigFields, ReaderNamesFileKeyAndValue) {
  const std::string base = "early = true\n[toy]\nsize = 3\nexp_lo = 0.0\nexp_hi = 1.0\n";
  auto err = [&](const std::string& extra, bool with_parent = true) { return read_error(base + extra, with_parent); };
  EXPECT_NE(err("lo = 0.2\nhi = 0.9\nedge = \"wrap\"\nnames = \"a\"\n")
                .find("toy.toml: toy.edge = \"wrap\": must be one of clamp, reflect"),
            std::string::npos);
  EXPECT_NE(err("lo = 0.5\nhi = 0.4\nedge = \"clamp\"\nnames = \"a\"\n")
                .find("toy.toml: toy.hi = 0.4: must be > toy.lo = 0.5"),
            std::string::npos);
  {  // the value given with --set is the one blamed
    auto doc =
        ConfigDoc::parse(base + "lo = 0.2\nhi = 0.9\nedge = \"clamp\"\nnames = \"a\"\n", "toy.toml", {"toy.lo=0.95"});
    const ConfigNode root = doc->root();
    Toy toy;
    try {
      toy_fields().read(root.child("toy"), toy, &root);
      ADD_FAILURE() << "accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), "toy.toml: toy.lo (set with --set) = 0.95: must be < toy.hi = 0.9");
    }
  }
  EXPECT_NE(err("lo = 0.2\nhi = 0.9\nedge = \"clamp\"\nnames = \"a, alias_b, b\"\n").find("\"b\" is named twice"),
            std::string::npos);
  EXPECT_NE(err("lo = 0.2\nhi = 0.9\nedge = \"clamp\"\nnames = [\"a\", \"z\"]\n")
                .find("toy.toml: toy.names[1] = \"z\": must be one of a, b, c, alias_b"),
            std::string::npos);
  EXPECT_NE(err("lo = 0.2\nedge = \"clamp\"\nnames = \"a\"\n").find("toy.hi: missing"), std::string::npos);
  // A field read from the enclosing table needs it.
  EXPECT_NE(err("lo = 0.2\nhi = 0.9\nedge = \"clamp\"\nnames = \"a\"\n", false).find("enclosing table"),
            std::string::npos);
}

TEST(ConfigFields, StringListsAndEnumTables) {
  auto doc = ConfigDoc::parse("a = [\"x\", \"y\"]\nb = \" x, y ,,z \"\nc = []\nd = [1]\ne = 2\n", "l.toml");
  const ConfigNode r = doc->root();
  EXPECT_EQ(r.strings("a"), (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(r.strings("b", {"x", "y", "z"}), (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_THROW(r.strings("b", {"x", "y"}), ConfigError);
  EXPECT_THROW(r.strings("c"), ConfigError);
  EXPECT_THROW(r.strings("d"), ConfigError);
  EXPECT_THROW(r.strings("e"), ConfigError);
  EXPECT_THROW(r.strings("missing"), ConfigError);
  EXPECT_EQ(split_list(" a, b ,,c "), (std::vector<std::string>{"a", "b", "c"}));

  Edge e = Edge::clamp;
  EXPECT_TRUE(string_to_enum(kEdges, "reflect", &e));
  EXPECT_EQ(e, Edge::reflect);
  EXPECT_FALSE(string_to_enum(kEdges, "wrap", &e));
  EXPECT_EQ(e, Edge::reflect);
  EXPECT_STREQ(enum_to_string(kEdges, Edge::clamp), "clamp");
  EXPECT_EQ(enum_names(kEdges), (std::vector<std::string>{"clamp", "reflect"}));
  EXPECT_EQ(format_toml_float(2.0), "2.0");
  EXPECT_EQ(format_toml_float(0.1), "0.10000000000000001");
  EXPECT_EQ(format_toml_float(1e300), "1.0000000000000001e+300");
}
