#include "internal/e57_xml.h"

#include <expat.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "scan2bim/core/error.h"

namespace scan2bim::formats::internal {
namespace {

// Deeper XML than this is not an E57 tree (the standard's is < 10 levels);
// the limit keeps the recursive walk off the stack's end on hostile input.
constexpr int kMaxDepth = 64;

struct Node {
  std::string name, text;
  std::map<std::string, std::string> attrs;
  std::vector<std::unique_ptr<Node>> children;
  const Node* Child(const std::string& n) const {
    for (const auto& c : children)
      if (c->name == n) return c.get();
    return nullptr;
  }
  const std::string* Attr(const std::string& n) const {
    auto it = attrs.find(n);
    return it == attrs.end() ? nullptr : &it->second;
  }
};

struct Builder {
  std::unique_ptr<Node> root;
  std::vector<Node*> stack;
  size_t overflow = 0;  // open elements beyond kMaxDepth, not kept
  bool too_deep = false;
};

void OnStart(void* data, const XML_Char* name, const XML_Char** attrs) {
  auto* b = static_cast<Builder*>(data);
  if (b->overflow > 0 || b->stack.size() >= size_t(kMaxDepth)) {
    ++b->overflow;
    b->too_deep = true;
    return;
  }
  auto node = std::make_unique<Node>();
  node->name = name;
  for (int i = 0; attrs[i]; i += 2) node->attrs[attrs[i]] = attrs[i + 1];
  Node* raw = node.get();
  if (b->stack.empty()) {
    b->root = std::move(node);
  } else {
    b->stack.back()->children.push_back(std::move(node));
  }
  b->stack.push_back(raw);
}

void OnEnd(void* data, const XML_Char*) {
  auto* b = static_cast<Builder*>(data);
  if (b->overflow > 0) {
    --b->overflow;
  } else {
    b->stack.pop_back();
  }
}

void OnText(void* data, const XML_Char* s, int len) {
  auto* b = static_cast<Builder*>(data);
  if (b->overflow == 0 && !b->stack.empty())
    b->stack.back()->text.append(s, static_cast<size_t>(len));
}

std::unique_ptr<Node> ParseTree(const std::string& path, const std::string& xml) {
  Builder b;
  XML_Parser p = XML_ParserCreate("UTF-8");
  if (!p) throw Error("read", path, "cannot create the XML parser");
  XML_SetUserData(p, &b);
  XML_SetElementHandler(p, OnStart, OnEnd);
  XML_SetCharacterDataHandler(p, OnText);
  const bool ok = XML_Parse(p, xml.data(), static_cast<int>(xml.size()), 1) != XML_STATUS_ERROR;
  std::string why = ok ? "" : XML_ErrorString(XML_GetErrorCode(p));
  const unsigned long line = XML_GetCurrentLineNumber(p);
  XML_ParserFree(p);
  if (!ok) {
    throw Error("read", path,
                "malformed E57 XML section: " + why + " at XML line " + std::to_string(line));
  }
  if (b.too_deep) {
    throw Error("read", path, "E57 XML nested deeper than 64 elements");
  }
  if (!b.root || b.root->name != "e57Root") {
    throw Error("read", path, "E57 XML section has no e57Root element");
  }
  return std::move(b.root);
}

std::string Trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r\n"), e = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? "" : s.substr(a, e - a + 1);
}

class Parser {
 public:
  explicit Parser(const std::string& path) : path_(path) {}

  [[noreturn]] void Fail(const std::string& cause) const { throw Error("read", path_, cause); }

  double ToDouble(const std::string& s, const std::string& what) const {
    const std::string t = Trim(s);
    if (t.empty()) return 0;  // E57: an empty value is the default, 0
    double v = 0;
    auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size())
      Fail("invalid number '" + t.substr(0, 40) + "' in E57 " + what);
    return v;
  }
  int64_t ToInt(const std::string& s, const std::string& what) const {
    const std::string t = Trim(s);
    if (t.empty()) return 0;
    int64_t v = 0;
    auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size())
      Fail("invalid integer '" + t.substr(0, 40) + "' in E57 " + what);
    return v;
  }
  int64_t IntAttr(const Node& n, const char* a, int64_t def) const {
    const std::string* s = n.Attr(a);
    return s ? ToInt(*s, n.name + " " + a) : def;
  }
  double DoubleAttr(const Node& n, const char* a, double def) const {
    const std::string* s = n.Attr(a);
    return s ? ToDouble(*s, n.name + " " + a) : def;
  }

  // The value of an Integer, ScaledInteger or Float element; `def` when absent.
  double Number(const Node* n, double def) const {
    if (!n) return def;
    const std::string* type = n->Attr("type");
    if (type && *type == "ScaledInteger") {
      return double(ToInt(n->text, n->name)) * DoubleAttr(*n, "scale", 1) +
             DoubleAttr(*n, "offset", 0);
    }
    if (type && *type == "Integer") return double(ToInt(n->text, n->name));
    return ToDouble(n->text, n->name);
  }

  E57Field Field(const Node& n) const {
    E57Field f;
    f.name = n.name;
    const std::string* type = n.Attr("type");
    const std::string t = type ? *type : "";
    if (t == "Integer" || t == "ScaledInteger") {
      f.kind = t == "Integer" ? E57Field::Kind::kInteger : E57Field::Kind::kScaledInteger;
      f.has_limits = n.Attr("minimum") && n.Attr("maximum");
      f.minimum = IntAttr(n, "minimum", std::numeric_limits<int64_t>::min());
      f.maximum = IntAttr(n, "maximum", std::numeric_limits<int64_t>::max());
      f.scale = DoubleAttr(n, "scale", 1);
      f.offset = DoubleAttr(n, "offset", 0);
      if (f.maximum < f.minimum) Fail("E57 field " + f.name + " has maximum < minimum");
      if (!std::isfinite(f.scale) || f.scale == 0 || !std::isfinite(f.offset))
        Fail("E57 field " + f.name + " has an invalid scale or offset");
      const uint64_t range = uint64_t(f.maximum) - uint64_t(f.minimum);
      f.bits = range == 0 ? 0 : 64 - __builtin_clzll(range);
    } else if (t == "Float") {
      const std::string* prec = n.Attr("precision");
      if (prec && *prec != "single" && *prec != "double")
        Fail("E57 field " + f.name + " has unknown precision '" + *prec + "'");
      f.kind = E57Field::Kind::kFloat;
      f.bits = prec && *prec == "single" ? 32 : 64;
      f.has_limits = n.Attr("minimum") && n.Attr("maximum");
      f.float_min = DoubleAttr(n, "minimum", -std::numeric_limits<double>::max());
      f.float_max = DoubleAttr(n, "maximum", std::numeric_limits<double>::max());
    } else {
      Fail("unsupported E57 prototype type '" + t + "' of field " + n.name +
           " (expected Integer, ScaledInteger or Float)");
    }
    return f;
  }

  // Terminal fields in depth-first order, the order of the bytestreams.
  void Prototype(const Node& n, std::vector<E57Field>* out) const {
    for (const auto& c : n.children) {
      const std::string* type = c->Attr("type");
      if (type && *type == "Structure") {
        Prototype(*c, out);
      } else {
        out->push_back(Field(*c));
      }
    }
  }

  E57Scan Scan(const Node& s, size_t index) const {
    E57Scan scan;
    if (const Node* n = s.Child("name")) scan.name = Trim(n->text);
    if (const Node* n = s.Child("guid")) scan.guid = Trim(n->text);
    if (const Node* pose = s.Child("pose")) {
      scan.has_pose = true;
      if (const Node* r = pose->Child("rotation")) {
        scan.rotation = {Number(r->Child("w"), 0), Number(r->Child("x"), 0),
                         Number(r->Child("y"), 0), Number(r->Child("z"), 0)};
        const double norm = scan.rotation.norm();
        if (!(norm > 1e-9) || !std::isfinite(norm))
          Fail("E57 scan " + std::to_string(index) + " has a zero or invalid pose quaternion");
        scan.rotation /= norm;
      }
      if (const Node* t = pose->Child("translation")) {
        scan.translation = {Number(t->Child("x"), 0), Number(t->Child("y"), 0),
                            Number(t->Child("z"), 0)};
        if (!scan.translation.allFinite())
          Fail("E57 scan " + std::to_string(index) + " has a non-finite pose translation");
      }
    }
    if (const Node* l = s.Child("intensityLimits")) {
      scan.has_intensity_limits = true;
      scan.intensity_min = Number(l->Child("intensityMinimum"), 0);
      scan.intensity_max = Number(l->Child("intensityMaximum"), 0);
    }
    if (const Node* l = s.Child("colorLimits")) {
      scan.has_color_limits = true;
      const char* names[3] = {"Red", "Green", "Blue"};
      for (int c = 0; c < 3; ++c) {
        scan.color_min[c] = Number(l->Child(std::string("color") + names[c] + "Minimum"), 0);
        scan.color_max[c] = Number(l->Child(std::string("color") + names[c] + "Maximum"), 0);
      }
    }
    const Node* points = s.Child("points");
    const std::string* ptype = points ? points->Attr("type") : nullptr;
    if (!ptype || *ptype != "CompressedVector")
      Fail("E57 scan " + std::to_string(index) + " has no points CompressedVector");
    const int64_t offset = IntAttr(*points, "fileOffset", -1);
    const int64_t count = IntAttr(*points, "recordCount", -1);
    if (offset < 0 || count < 0)
      Fail("E57 scan " + std::to_string(index) + " lacks a valid fileOffset or recordCount");
    scan.file_offset = uint64_t(offset);
    scan.record_count = uint64_t(count);
    const Node* proto = points->Child("prototype");
    if (!proto) Fail("E57 scan " + std::to_string(index) + " has no prototype");
    Prototype(*proto, &scan.fields);
    if (const Node* codecs = points->Child("codecs"); codecs && !codecs->children.empty())
      Fail("E57 scan " + std::to_string(index) +
           " uses codecs; only the default bitPackCodec is supported");
    return scan;
  }

 private:
  std::string path_;
};

}  // namespace

std::vector<E57Scan> ParseE57Xml(const std::string& path, const std::string& xml) {
  const std::unique_ptr<Node> root = ParseTree(path, xml);
  Parser parser(path);
  std::vector<E57Scan> scans;
  const Node* data3d = root->Child("data3D");
  if (!data3d) return scans;
  for (const auto& c : data3d->children) {
    if (c->name != "vectorChild") continue;
    scans.push_back(parser.Scan(*c, scans.size()));
  }
  return scans;
}

}  // namespace scan2bim::formats::internal
