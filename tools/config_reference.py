#!/usr/bin/python3
"""Write the README's configuration reference from proto/config.proto.

    /usr/bin/python3 tools/config_reference.py            # rewrite README.md
    /usr/bin/python3 tools/config_reference.py --check    # is README.md current?
    /usr/bin/python3 tools/config_reference.py --print    # the generated part
    /usr/bin/python3 tools/config_reference.py --undocumented
    /usr/bin/python3 tools/config_reference.py --self-test

The proto is parsed here (standard library only, no protoc): messages, nested
messages and enums, oneofs, repeated and map fields, reserved ranges, options.
A field's meaning is its own comment in the proto, the comment block directly
above it (no blank line between) and the comment after it on its line, as
protoc attaches them; a comment block separated by a blank line documents
nothing. Starting from `message RunConfig`, every message and enum reachable
through its fields gets a subsection, depth first in field order, with the
text-format path where it is written and a `| field | type | meaning |` table.
Wire messages that no config reaches are left out.

The generated Markdown replaces what lies between the lines
`<!-- config-reference:begin -->` and `<!-- config-reference:end -->` of
README.md. Type links use the anchors GitHub gives the emitted headings
(lowercased, punctuation dropped, spaces to '-', '-1', '-2' for repeats of
a heading earlier in the README).

--check changes nothing: it exits 1, with a diff, when README.md is not what
this script would write, or when a reachable field has no comment in the
proto (naming message, field and proto line) and no entry in FALLBACK below;
it exits 2 when the markers are missing or the proto cannot be parsed (with
the line). The ctest config_reference_test runs it.
"""

import argparse
import difflib
import os
import re
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_PROTO = os.path.join(REPO, "proto", "config.proto")
DEFAULT_README = os.path.join(REPO, "README.md")
BEGIN = "<!-- config-reference:begin -->"
END = "<!-- config-reference:end -->"
ROOT = "RunConfig"
HEADING = "####"  # the markers sit under "### Every field" in "## Configuration"

# Meanings for reachable fields that have no comment in the proto yet, keyed
# by (message, field). A stop-gap: the proto's own comment is the place (a
# proto comment, once written, wins over the entry here, and --check notes
# the entry as removable). Entries naming no reachable field fail --check.
FALLBACK = {}

SCALARS = {
    "double", "float", "int32", "int64", "uint32", "uint64", "sint32", "sint64",
    "fixed32", "fixed64", "sfixed32", "sfixed64", "bool", "string", "bytes",
}


class ProtoError(Exception):
    """A proto that cannot be parsed or resolved; exit 2."""

    def __init__(self, line, message):
        super().__init__(message)
        self.line = line
        self.message = message


class SetupError(Exception):
    """README markers missing or unusable, files unreadable; exit 2."""


# ------------------------------------------------------------------ tokens

TOKEN_RE = re.compile(
    r"""(?P<nl>\n)
      | (?P<ws>[ \t\r\f\v]+)
      | (?P<lc>//[^\n]*)
      | (?P<bc>/\*.*?\*/)
      | (?P<str>"(?:[^"\\\n]|\\.)*"|'(?:[^'\\\n]|\\.)*')
      | (?P<ident>[A-Za-z_][A-Za-z0-9_]*)
      | (?P<num>0[xX][0-9A-Fa-f]+|[0-9]+(?:\.[0-9]*)?(?:[eE][+-]?[0-9]+)?|\.[0-9]+(?:[eE][+-]?[0-9]+)?)
      | (?P<sym>[{}\[\]()<>;,=.:+\-/])""",
    re.X | re.S,
)


class Tok:
    __slots__ = ("kind", "text", "line", "last_on_line")

    def __init__(self, kind, text, line):
        self.kind, self.text, self.line, self.last_on_line = kind, text, line, False

    def __repr__(self):
        return "%s %r @%d" % (self.kind, self.text, self.line)


class Comment:
    __slots__ = ("start", "end", "text", "own_line")

    def __init__(self, start, end, text, own_line):
        self.start, self.end, self.text, self.own_line = start, end, text, own_line


def comment_text(raw):
    """The words of one // or /* */ comment, markers and leading '*' removed."""
    if raw.startswith("//"):
        return raw[2:].strip()
    body = raw[2:-2]
    lines = []
    for ln in body.split("\n"):
        ln = ln.strip()
        if ln.startswith("*"):
            ln = ln[1:].strip()
        lines.append(ln)
    return " ".join(x for x in lines if x)


def tokenize(text):
    tokens, comments = [], []
    line, pos = 1, 0
    code_on_line = False  # a code token seen on the current line already
    while pos < len(text):
        m = TOKEN_RE.match(text, pos)
        if not m:
            ch = text[pos]
            if ch in "\"'":
                raise ProtoError(line, "unterminated string")
            raise ProtoError(line, "unexpected character %r" % ch)
        kind, value = m.lastgroup, m.group()
        pos = m.end()
        if kind == "nl":
            if tokens and tokens[-1].line == line:
                tokens[-1].last_on_line = True
            line += 1
            code_on_line = False
        elif kind == "ws":
            pass
        elif kind in ("lc", "bc"):
            end = line + value.count("\n")
            comments.append(Comment(line, end, comment_text(value), not code_on_line))
            if end != line:
                if tokens and tokens[-1].line == line:
                    tokens[-1].last_on_line = True
                line = end
                code_on_line = False
        else:
            if kind == "sym" and value == "/":
                if text.startswith("/*", m.start()):
                    raise ProtoError(line, "unterminated /* comment")
                raise ProtoError(line, "unexpected character '/'")
            tokens.append(Tok(kind, value, line))
            code_on_line = True
    if tokens and tokens[-1].line == line:
        tokens[-1].last_on_line = True
    return tokens, comments


# ------------------------------------------------------------------ model


class Field:
    def __init__(self, name, number, type_name, label, line, end_line):
        self.name = name
        self.number = number
        self.type_name = type_name  # as written: "uint32", "MapSource", ".pkg.X"
        self.label = label  # "", "optional", "repeated", "required"
        self.line = line
        self.end_line = end_line
        self.oneof = None
        self.map_key = None  # set for map<K, V>: type_name is then V
        self.comment = ""
        self.resolved = None  # Message or Enum for a non-scalar type

    @property
    def is_map(self):
        return self.map_key is not None


class Message:
    def __init__(self, name, full_name, line, parent):
        self.name = name
        self.full_name = full_name  # with the package: "graphprox.proto.RunConfig"
        self.line = line
        self.parent = parent  # enclosing Message or None
        self.comment = ""
        self.fields = []  # in source order, oneof members at their place
        self.oneofs = []  # [(name, [Field])]
        self.kind = "message"


class Enum:
    def __init__(self, name, full_name, line, parent):
        self.name = name
        self.full_name = full_name
        self.line = line
        self.parent = parent
        self.comment = ""
        self.values = []  # [(name, number, comment, line)]
        self.kind = "enum"


class Proto:
    def __init__(self):
        self.syntax = "proto2"
        self.package = ""
        self.types = {}  # full name -> Message or Enum
        self.order = []  # every type in source order


# ------------------------------------------------------------------ parser


class Parser:
    def __init__(self, text):
        self.tokens, comments = tokenize(text)
        self.i = 0
        self.proto = Proto()
        self.own_by_end = {}  # last line -> own-line comment block part
        self.trailing = {}  # line -> first comment after code on that line
        for c in comments:
            if c.own_line:
                self.own_by_end[c.end] = c
            elif c.start not in self.trailing:
                self.trailing[c.start] = c

    # tokens
    def peek(self, k=0):
        j = self.i + k
        return self.tokens[j] if j < len(self.tokens) else None

    def line(self):
        t = self.peek()
        return t.line if t else (self.tokens[-1].line if self.tokens else 1)

    def next(self):
        t = self.peek()
        if t is None:
            raise ProtoError(self.line(), "unexpected end of file")
        self.i += 1
        return t

    def at(self, text):
        t = self.peek()
        return t is not None and t.kind != "str" and t.text == text

    def expect(self, text):
        t = self.next()
        if t.text != text or t.kind == "str":
            raise ProtoError(t.line, "expected '%s', got '%s'" % (text, t.text))
        return t

    def ident(self, what):
        t = self.next()
        if t.kind != "ident":
            raise ProtoError(t.line, "expected %s, got '%s'" % (what, t.text))
        return t.text

    def full_ident(self, what):
        parts = []
        if self.at("."):
            self.next()
            parts.append("")
        parts.append(self.ident(what))
        while self.at("."):
            self.next()
            parts.append(self.ident(what))
        return ".".join(parts)

    def integer(self, what):
        neg = False
        if self.at("-"):
            self.next()
            neg = True
        t = self.next()
        if t.kind != "num" or not re.fullmatch(r"0[xX][0-9A-Fa-f]+|[0-9]+", t.text):
            raise ProtoError(t.line, "expected %s (an integer), got '%s'" % (what, t.text))
        v = int(t.text, 0) if not re.fullmatch(r"0[0-7]+", t.text) else int(t.text, 8)
        return -v if neg else v

    def skip_statement(self):
        """Skips to the ';' ending a statement, over balanced brackets."""
        depth = 0
        while True:
            t = self.next()
            if t.kind == "str":
                continue
            if t.text in "{[(":
                depth += 1
            elif t.text in "}])":
                depth -= 1
                if depth < 0:
                    raise ProtoError(t.line, "unbalanced '%s'" % t.text)
                if depth == 0 and t.text == "}" and not self.at(";"):
                    return t
            elif t.text == ";" and depth == 0:
                return t

    def skip_block(self):
        """Skips 'name ... { ... }' (service, extend)."""
        while not self.at("{"):
            self.next()
        depth = 0
        while True:
            t = self.next()
            if t.kind == "str":
                continue
            if t.text == "{":
                depth += 1
            elif t.text == "}":
                depth -= 1
                if depth == 0:
                    return

    def skip_options(self):
        if self.at("["):
            depth = 0
            while True:
                t = self.next()
                if t.kind == "str":
                    continue
                if t.text == "[":
                    depth += 1
                elif t.text == "]":
                    depth -= 1
                    if depth == 0:
                        return

    # comments
    def leading(self, line):
        block, ln = [], line - 1
        while ln in self.own_by_end:
            c = self.own_by_end[ln]
            block.insert(0, c.text)
            ln = c.start - 1
        return " ".join(x for x in block if x)

    def trailing_on(self, tok):
        if not tok.last_on_line:
            return ""
        c = self.trailing.get(tok.line)
        return c.text if c else ""

    def doc(self, start_line, end_tok):
        parts = [self.leading(start_line), self.trailing_on(end_tok)]
        return " ".join(p for p in parts if p)

    # grammar
    def parse(self):
        p = self.proto
        while self.peek() is not None:
            t = self.peek()
            if t.kind != "ident" and not self.at(";"):
                raise ProtoError(t.line, "unexpected '%s' at the top level" % t.text)
            if self.at(";"):
                self.next()
            elif t.text in ("syntax", "edition"):
                self.next()
                self.expect("=")
                s = self.next()
                if s.kind != "str":
                    raise ProtoError(s.line, "expected a quoted syntax, got '%s'" % s.text)
                p.syntax = s.text[1:-1]
                self.expect(";")
            elif t.text == "package":
                self.next()
                p.package = self.full_ident("a package name")
                self.expect(";")
            elif t.text in ("import", "option"):
                self.skip_statement()
            elif t.text == "message":
                self.message(None)
            elif t.text == "enum":
                self.enum(None)
            elif t.text in ("service", "extend"):
                self.skip_block()
            else:
                raise ProtoError(t.line, "unexpected '%s' at the top level" % t.text)
        return p

    def qualify(self, parent, name):
        if parent is not None:
            return parent.full_name + "." + name
        return (self.proto.package + "." + name) if self.proto.package else name

    def add_type(self, ty):
        if ty.full_name in self.proto.types:
            other = self.proto.types[ty.full_name]
            raise ProtoError(ty.line, "%s is defined twice (first on line %d)"
                             % (ty.full_name, other.line))
        self.proto.types[ty.full_name] = ty
        self.proto.order.append(ty)

    def message(self, parent):
        kw = self.expect("message")
        name = self.ident("a message name")
        msg = Message(name, self.qualify(parent, name), kw.line, parent)
        open_tok = self.expect("{")
        msg.comment = self.doc(kw.line, open_tok)
        self.add_type(msg)
        names, numbers = {}, {}
        while not self.at("}"):
            if self.peek() is None:
                raise ProtoError(kw.line, "message %s is not closed" % name)
            t = self.peek()
            if self.at(";"):
                self.next()
            elif t.text == "message" and t.kind == "ident":
                self.message(msg)
            elif t.text == "enum" and t.kind == "ident":
                self.enum(msg)
            elif t.text == "oneof" and t.kind == "ident":
                self.oneof(msg, names, numbers)
            elif t.text in ("reserved", "extensions", "option") and t.kind == "ident":
                self.skip_statement()
            elif t.text == "extend" and t.kind == "ident":
                self.skip_block()
            else:
                self.field(msg, None, names, numbers)
        self.expect("}")
        return msg

    def oneof(self, msg, names, numbers):
        kw = self.expect("oneof")
        name = self.ident("a oneof name")
        self.expect("{")
        members = []
        while not self.at("}"):
            if self.peek() is None:
                raise ProtoError(kw.line, "oneof %s is not closed" % name)
            if self.at(";"):
                self.next()
            elif self.at("option"):
                self.skip_statement()
            else:
                members.append(self.field(msg, name, names, numbers))
        self.expect("}")
        if not members:
            raise ProtoError(kw.line, "oneof %s has no fields" % name)
        msg.oneofs.append((name, members))

    def field(self, msg, oneof, names, numbers):
        first = self.peek()
        label = ""
        if first.kind == "ident" and first.text in ("optional", "repeated", "required"):
            if oneof is not None:
                raise ProtoError(first.line, "a oneof field takes no label ('%s')" % first.text)
            label = self.next().text
        map_key = None
        if self.at("map") and self.peek(1) is not None and self.peek(1).text == "<":
            if label:
                raise ProtoError(first.line, "a map field takes no label")
            self.next()
            self.expect("<")
            map_key = self.full_ident("a map key type")
            if map_key not in SCALARS or map_key in ("double", "float", "bytes"):
                raise ProtoError(first.line, "map key type %s is not allowed" % map_key)
            self.expect(",")
            type_name = self.full_ident("a map value type")
            self.expect(">")
        else:
            t = self.peek()
            if t.kind == "ident" and t.text == "group":
                raise ProtoError(t.line, "groups are not supported")
            type_name = self.full_ident("a field type")
        name = self.ident("a field name")
        self.expect("=")
        number = self.integer("a field number")
        self.skip_options()
        end = self.expect(";")
        if name in names:
            raise ProtoError(first.line, "field %s.%s is defined twice (first on line %d)"
                             % (msg.name, name, names[name]))
        if number in numbers:
            raise ProtoError(first.line, "field number %d of %s is used twice (first on line %d)"
                             % (number, msg.name, numbers[number]))
        names[name], numbers[number] = first.line, first.line
        f = Field(name, number, type_name, label, first.line, end.line)
        f.oneof = oneof
        f.map_key = map_key
        f.comment = self.doc(first.line, end)
        msg.fields.append(f)
        return f

    def enum(self, parent):
        kw = self.expect("enum")
        name = self.ident("an enum name")
        en = Enum(name, self.qualify(parent, name), kw.line, parent)
        open_tok = self.expect("{")
        en.comment = self.doc(kw.line, open_tok)
        self.add_type(en)
        while not self.at("}"):
            if self.peek() is None:
                raise ProtoError(kw.line, "enum %s is not closed" % name)
            t = self.peek()
            if self.at(";"):
                self.next()
            elif t.kind == "ident" and t.text in ("option", "reserved"):
                self.skip_statement()
            else:
                vname = self.ident("an enum value name")
                self.expect("=")
                number = self.integer("an enum value number")
                self.skip_options()
                end = self.expect(";")
                en.values.append((vname, number, self.doc(t.line, end), t.line))
        self.expect("}")
        return en


def resolve(proto):
    """Links every field's type to its Message or Enum (protobuf scoping)."""
    for ty in proto.order:
        if ty.kind != "message":
            continue
        for f in ty.fields:
            if f.type_name in SCALARS:
                continue
            f.resolved = lookup(proto, ty, f.type_name)
            if f.resolved is None:
                raise ProtoError(f.line, "%s.%s: unknown type %s" % (ty.name, f.name, f.type_name))


def lookup(proto, scope, name):
    if name.startswith("."):
        return proto.types.get(name[1:])
    first, _, rest = name.partition(".")
    # Innermost scope first: the message, its parents, the package, its parents.
    scopes = []
    m = scope
    while m is not None:
        scopes.append(m.full_name)
        m = m.parent
    pkg = proto.package.split(".") if proto.package else []
    for k in range(len(pkg), -1, -1):
        scopes.append(".".join(pkg[:k]))
    for s in scopes:
        head = (s + "." + first) if s else first
        if head in proto.types:
            target = (head + "." + rest) if rest else head
            return proto.types.get(target)
    return None


def parse_proto(text):
    p = Parser(text).parse()
    if p.syntax not in ("proto3", "proto2"):
        raise ProtoError(1, "unsupported syntax '%s'" % p.syntax)
    resolve(p)
    return p


# ------------------------------------------------------------------ reachability


def display_name(proto, ty):
    pkg = proto.package + "." if proto.package else ""
    return ty.full_name[len(pkg):] if ty.full_name.startswith(pkg) else ty.full_name


def reachable(proto, root_name):
    """[(type, [path])] from the root, depth first in field order.

    A path is the list of fields from the root to where the type is written;
    the root's is []. Every acyclic path is listed, the first one found first.
    """
    root = lookup(proto, None, root_name)
    if root is None or root.kind != "message":
        raise ProtoError(1, "no message %s in the proto" % root_name)
    order, paths = [], {}

    def visit(ty, path, on_path):
        if ty.full_name not in paths:
            paths[ty.full_name] = []
            order.append(ty)
        paths[ty.full_name].append(path)
        if ty.kind != "message":
            return
        for f in ty.fields:
            if f.resolved is not None and f.resolved.full_name not in on_path:
                visit(f.resolved, path + [f], on_path | {f.resolved.full_name})

    visit(root, [], {root.full_name})
    return [(ty, paths[ty.full_name]) for ty in order]


# ------------------------------------------------------------------ markdown


def slug(text):
    """GitHub's heading anchor (github-slugger) without the duplicate suffix."""
    text = text.strip().lower()
    out = []
    for ch in text:
        if ch.isalnum() or ch in "-_":
            out.append(ch)
        elif ch == " ":
            out.append("-")
    return "".join(out)


def heading_text(raw):
    """The rendered text of an ATX heading's source, near enough for anchors."""
    t = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", raw)
    t = re.sub(r"<[^>]+>", "", t)
    t = t.replace("`", "")
    t = re.sub(r"(\*+)([^*]+)\1", r"\2", t)
    return t


HEADING_RE = re.compile(r"^ {0,3}(#{1,6})(?:[ \t]+(.*?))?(?:[ \t]+#+)?[ \t]*$")
FENCE_RE = re.compile(r"^ {0,3}(`{3,}|~{3,})")


def headings(lines):
    """ATX headings outside fenced code: [(level, text)]."""
    out, fence = [], None
    for ln in lines:
        m = FENCE_RE.match(ln)
        if fence is not None:
            if m and m.group(1)[0] == fence[0] and len(m.group(1)) >= len(fence):
                fence = None
            continue
        if m:
            fence = m.group(1)
            continue
        h = HEADING_RE.match(ln)
        if h:
            out.append((len(h.group(1)), heading_text(h.group(2) or "")))
    return out


class Slugger:
    def __init__(self):
        self.seen = {}

    def add(self, text):
        base = slug(text)
        s, n = base, self.seen.get(base, 0)
        while s in self.seen:
            n += 1
            s = "%s-%d" % (base, n)
        self.seen[base] = n
        self.seen[s] = self.seen.get(s, 0)
        return s


def escape(text):
    """Markdown-safe table cell text: pipes escaped everywhere, and outside
    code spans backslashes, '<', '&' before an entity, '*', and '_' at a
    word boundary (emphasis)."""
    out = []
    for k, part in enumerate(re.split(r"(`[^`]*`)", text)):
        if k % 2 == 1:
            out.append(part.replace("|", "\\|"))
            continue
        part = part.replace("\\", "\\\\").replace("|", "\\|")
        part = re.sub(r"&(?=#?[A-Za-z0-9]+;)", "&amp;", part)
        part = part.replace("<", "&lt;").replace("*", "\\*")
        part = re.sub(r"(?<![A-Za-z0-9])_|_(?![A-Za-z0-9])", r"\\_", part)
        out.append(part)
    return "".join(out)


def text_path(path, inner="..."):
    """`sim { reward { ... } }`: where the fields of path are written; inner is
    the text inside the last one ("" for an empty message)."""
    for f in reversed(path):
        if f.is_map:
            inner = "%s { key: ... value %s }" % (f.name, "{ %s }" % inner if inner else "{}")
        else:
            inner = "%s { %s }" % (f.name, inner) if inner else "%s {}" % f.name
    return inner


def enum_path(path, value):
    """`a { b: VALUE }`: where the enum field ending path is written."""
    last = path[-1]
    if last.is_map:
        leaf = "%s { key: ... value: %s }" % (last.name, value)
    else:
        leaf = "%s: %s" % (last.name, value)
    return text_path(path[:-1], leaf) if len(path) > 1 else leaf


class Reference:
    """The generated Markdown, plus the fields without a comment."""

    def __init__(self, proto, root=ROOT, fallback=None, slugger=None):
        self.proto = proto
        self.fallback = FALLBACK if fallback is None else fallback
        self.types = reachable(proto, root)
        self.undocumented = []  # (message, field, line) without comment nor fallback
        self.fallback_used = []  # (message, field, line) documented by FALLBACK only
        self.fallback_unneeded = []  # FALLBACK keys whose field now has a comment
        self.fallback_unknown = []  # FALLBACK keys naming no reachable field
        slugger = slugger or Slugger()
        self.anchor = {}
        for ty, _ in self.types:
            self.anchor[ty.full_name] = slugger.add(display_name(proto, ty))
        self.markdown = self.render()

    def type_cell(self, f):
        def one(type_name, resolved):
            if resolved is None:
                return "`%s`" % type_name
            return "[%s](#%s)" % (display_name(self.proto, resolved), self.anchor[resolved.full_name])

        if f.is_map:
            cell = "map `%s` → %s" % (f.map_key, one(f.type_name, f.resolved))
        else:
            cell = one(f.type_name, f.resolved)
            if f.label:
                cell = f.label + " " + cell
        if f.oneof:
            cell += ", oneof `%s`" % f.oneof
        return cell

    def meaning(self, msg, f):
        key = (display_name(self.proto, msg), f.name)
        if f.comment:
            if key in self.fallback:
                self.fallback_unneeded.append(key)
            return f.comment
        if key in self.fallback:
            self.fallback_used.append((key[0], key[1], f.line))
            return self.fallback[key]
        self.undocumented.append((key[0], key[1], f.line))
        return ""

    def render(self):
        p = self.proto
        out = [BEGIN,
               "<!-- Generated by tools/config_reference.py from the proto's comments: edit "
               "those, then run /usr/bin/python3 tools/config_reference.py. -->"]
        known = set()
        for ty, paths in self.types:
            name = display_name(p, ty)
            out += ["", "%s %s" % (HEADING, name), ""]
            if ty.comment:
                out += [escape(ty.comment), ""]
            where = []
            for path in paths:
                if not path:
                    where.append("at the top level of the config file")
                elif ty.kind == "enum":
                    where.append("`%s`" % enum_path(path, ty.values[0][0] if ty.values else "..."))
                elif ty.kind == "message" and not ty.fields:
                    where.append("`%s`" % text_path(path, ""))
                else:
                    where.append("`%s`" % text_path(path))
            out.append("Written " + "; or ".join(where) + ".")
            if ty.kind == "enum":
                out += ["", "| value | number | meaning |", "| --- | --- | --- |"]
                for vname, number, comment, _ in ty.values:
                    out.append("| `%s` | %d | %s |" % (vname, number, escape(comment)))
                continue
            for oname, members in ty.oneofs:
                out += ["", "Set at most one of %s (oneof `%s`)." % (
                    ", ".join("`%s`" % m.name for m in members), oname)]
            if not ty.fields:
                out += ["", "No fields."]
                continue
            out += ["", "| field | type | meaning |", "| --- | --- | --- |"]
            for f in ty.fields:
                known.add((name, f.name))
                out.append("| `%s` | %s | %s |" % (f.name, self.type_cell(f),
                                                 escape(self.meaning(ty, f))))
        out += ["", END]
        self.fallback_unknown = sorted(k for k in self.fallback if k not in known)
        return "\n".join(out) + "\n"


# ------------------------------------------------------------------ README


def split_readme(text, label="README.md"):
    """(before, after) around the marker lines, or SetupError."""
    lines = text.splitlines(keepends=True)
    begins = [i for i, ln in enumerate(lines) if ln.strip() == BEGIN]
    ends = [i for i, ln in enumerate(lines) if ln.strip() == END]
    if len(begins) != 1 or len(ends) != 1:
        raise SetupError(
            "%s: needs exactly one line '%s' and one line '%s' (found %d and %d); put them "
            "under '### Every field' in '## Configuration'" % (label, BEGIN, END, len(begins), len(ends)))
    b, e = begins[0], ends[0]
    if e < b:
        raise SetupError("%s:%d: '%s' comes before '%s' (line %d)" % (label, e + 1, END, BEGIN, b + 1))
    return "".join(lines[:b]), "".join(lines[e + 1:])


def build(proto_text, readme_text, readme_label="README.md", fallback=None):
    """(expected README text, Reference)."""
    proto = parse_proto(proto_text)
    before, after = split_readme(readme_text, readme_label)
    slugger = Slugger()
    for _, h in headings(before.splitlines()):
        slugger.add(h)
    ref = Reference(proto, fallback=fallback, slugger=slugger)
    if before and not before.endswith("\n"):
        before += "\n"
    return before + ref.markdown + after, ref


def report_fields(ref, proto_label, check):
    """Prints the documentation problems; returns True when --check must fail."""
    failed = False
    for msg, field, line in ref.undocumented:
        kind = "error" if check else "warning"
        print("%s:%d: %s: %s.%s has no comment; document it in the proto (a comment above the "
              "field or after it on its line)" % (proto_label, line, kind, msg, field),
              file=sys.stderr)
        failed = True
    for msg, field in ref.fallback_unknown:
        print("tools/config_reference.py: error: FALLBACK names %s.%s, which is no field "
              "reachable from %s; remove the entry" % (msg, field, ROOT), file=sys.stderr)
        failed = True
    if check:
        for msg, field in ref.fallback_unneeded:
            print("tools/config_reference.py: note: %s.%s now has a comment in the proto; its "
                  "FALLBACK entry can go" % (msg, field), file=sys.stderr)
    return failed


def relative(path):
    try:
        return os.path.relpath(path, REPO) if path.startswith(REPO) else path
    except ValueError:
        return path


def run(args):
    proto_label, readme_label = relative(args.proto), relative(args.readme)
    try:
        with open(args.proto, encoding="utf-8") as fh:
            proto_text = fh.read()
        with open(args.readme, encoding="utf-8") as fh:
            readme_text = fh.read()
    except OSError as e:
        raise SetupError("cannot read %s: %s" % (e.filename, e.strerror))
    try:
        if args.undocumented:  # the proto alone
            ref = Reference(parse_proto(proto_text))
        else:
            expected, ref = build(proto_text, readme_text, readme_label)
    except ProtoError as e:
        raise SetupError("%s:%d: error: %s" % (proto_label, e.line, e.message))

    if args.undocumented:
        for msg, field, line in ref.undocumented + ref.fallback_used:
            covered = "FALLBACK" if (msg, field, line) in ref.fallback_used else "none"
            print("%s:%d: %s.%s (fallback: %s)" % (proto_label, line, msg, field, covered))
        return 0
    if args.print:
        report_fields(ref, proto_label, False)
        sys.stdout.write(ref.markdown)
        return 0
    if args.check:
        failed = report_fields(ref, proto_label, True)
        if expected != readme_text:
            diff = difflib.unified_diff(
                readme_text.splitlines(keepends=True), expected.splitlines(keepends=True),
                readme_label + " (as it is)", readme_label + " (from " + proto_label + ")")
            sys.stdout.writelines(diff)
            print("%s: the configuration reference is not current with %s; run "
                  "/usr/bin/python3 tools/config_reference.py" % (readme_label, proto_label),
                  file=sys.stderr)
            failed = True
        if not failed:
            print("%s: configuration reference current (%d sections, %d fields from %s)"
                  % (readme_label, len(ref.types),
                     sum(len(t.fields) for t, _ in ref.types if t.kind == "message"), proto_label))
        return 1 if failed else 0
    report_fields(ref, proto_label, False)
    if expected == readme_text:
        print("%s: configuration reference already current" % readme_label)
        return 0
    directory = os.path.dirname(os.path.abspath(args.readme))
    fd, tmp = tempfile.mkstemp(prefix=".README.", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(expected)
        os.chmod(tmp, os.stat(args.readme).st_mode & 0o7777)
        os.replace(tmp, args.readme)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    print("%s: configuration reference updated from %s" % (readme_label, proto_label))
    return 0


# ------------------------------------------------------------------ self-test

SELF_TEST_PROTO = r'''
// File comment: detached from everything.
syntax = "proto3";
package demo.v1;
import "google/protobuf/any.proto";
option java_package = "x.y";

// Top-level enum, used by the root.
enum Mode {
  MODE_OFF = 0;  // nothing
  MODE_ON = 1 [deprecated = true];  // everything | all
}

// Unreachable wire message.
message Wire { uint32 x = 1; }

// The root. It has
// two comment lines.
message Root {
  // Leading, one line.
  string name = 1;  // and trailing
  /* A block
   * comment. */
  Inner inner = 2;
  optional uint32 count = 3;    // count <n>, default 2, a*b
  repeated Inner.Deep deeps = 4;  // several

  // Room for later parts.
  reserved 5 to 9;  // not a field comment
  Mode mode = 10;
  oneof source {
    string file = 11;            // a file, relative
    .demo.v1.Inner.Deep deep = 12;  // fully qualified
  }
  map<string, Leaf> leaves = 13;  // by name
  int32 undocumented = 14;

  int32 fallback_me = 15;
}

message Leaf {}

message Inner {
  // Nested, leading.
  message Deep {
    Inner.Kind kind = 1;  // a nested enum, scoped
    Root back = 2;        // a cycle to the root
  }
  enum Kind {
    KIND_A = 0;
  }
  Deep deep = 1 [json_name = "d"];  // nested type by its short name
}
'''


def self_test():
    failures = []

    def check(what, cond):
        if not cond:
            failures.append(what)
            print("FAIL %s" % what)
        else:
            print("ok   %s" % what)

    p = parse_proto(SELF_TEST_PROTO)
    root = p.types["demo.v1.Root"]
    f = {x.name: x for x in root.fields}
    check("package and syntax", p.package == "demo.v1" and p.syntax == "proto3")
    check("message comment joins lines", root.comment == "The root. It has two comment lines.")
    check("leading + trailing", f["name"].comment == "Leading, one line. and trailing")
    check("block comment", f["inner"].comment == "A block comment.")
    check("optional label", f["count"].label == "optional")
    check("repeated nested type", f["deeps"].label == "repeated"
          and f["deeps"].resolved is p.types["demo.v1.Inner.Deep"])
    check("reserved comment does not leak", f["mode"].comment == "")
    check("enum field resolves", f["mode"].resolved is p.types["demo.v1.Mode"])
    check("oneof members", [m.name for m in root.oneofs[0][1]] == ["file", "deep"]
          and f["file"].oneof == "source" and f["deep"].oneof == "source")
    check("fully-qualified type", f["deep"].resolved is p.types["demo.v1.Inner.Deep"])
    check("map field", f["leaves"].map_key == "string"
          and f["leaves"].resolved is p.types["demo.v1.Leaf"])
    check("field lines", f["name"].line == 21 and f["undocumented"].line == 36)
    deep = {x.name: x for x in p.types["demo.v1.Inner.Deep"].fields}
    check("nested message comment", p.types["demo.v1.Inner.Deep"].comment == "Nested, leading.")
    check("scoped nested enum", deep["kind"].resolved is p.types["demo.v1.Inner.Kind"])
    check("enum values and comments", p.types["demo.v1.Mode"].values[1][:3]
          == ("MODE_ON", 1, "everything | all"))

    ref = Reference(p, root="Root", fallback={("Root", "fallback_me"): "from the table",
                                              ("Root", "gone"): "stale"})
    md = ref.markdown
    names = [display_name(p, t) for t, _ in ref.types]
    check("depth-first order, unreachable left out",
          names == ["Root", "Inner", "Inner.Deep", "Inner.Kind", "Mode", "Leaf"])
    check("anchors", ref.anchor["demo.v1.Inner.Deep"] == "innerdeep")
    check("type links", "| `deeps` | repeated [Inner.Deep](#innerdeep) | several |" in md)
    check("oneof shown", "| `file` | `string`, oneof `source` | a file, relative |" in md
          and "Set at most one of `file`, `deep` (oneof `source`)." in md)
    check("map shown", "| `leaves` | map `string` → [Leaf](#leaf) | by name |" in md)
    check("escaping", "| count &lt;n>, default 2, a\\*b |" in md
          and "everything \\| all" in md)
    check("paths", "Written `inner { deep { ... } }`; or `deeps { ... }`; or `deep { ... }`." in md
          and "Written at the top level of the config file." in md)
    check("enum paths", "Written `inner { deep { kind: KIND_A } }`; or `deeps { kind: KIND_A }`"
          in md and "Written `mode: MODE_OFF`." in md)
    check("empty message path", "Written `leaves { key: ... value {} }`.\n\nNo fields." in md)
    check("undocumented reported", ref.undocumented == [("Root", "mode", 30), ("Root", "undocumented", 36)])
    check("fallback used", ref.fallback_used == [("Root", "fallback_me", 38)]
          and "| `fallback_me` | `int32` | from the table |" in md)
    check("stale fallback reported", ref.fallback_unknown == [("Root", "gone")])

    for snippet, line in [("syntax = \"proto3\";\nmessage A {\n  uint32 x = ;\n}\n", 3),
                          ("syntax = \"proto3\";\nmessage A {\n  Missing m = 1;\n}\n", 3),
                          ("syntax = \"proto3\";\n\nmessage A {\n  uint32 x = 1;\n", 3),
                          ("syntax = \"proto3\";\n/* open\n\nmessage A {}\n", 2),
                          ("syntax = \"proto3\";\nmessage A { uint32 x = 1; uint32 y = 1; }\n", 2)]:
        try:
            parse_proto(snippet)
            check("parse error on line %d" % line, False)
        except ProtoError as e:
            check("parse error on line %d (%s)" % (line, e.message), e.line == line)
    try:
        parse_proto("syntax = \"proto3\";\n/* open\nmessage A {}\n")
    except ProtoError as e:
        check("unterminated comment named", e.message == "unterminated /* comment" and e.line == 2)

    check("slug rules", slug("Metrics (the same for every method)") == "metrics-the-same-for-every-method"
          and slug("Faults, bad input and memory") == "faults-bad-input-and-memory"
          and slug(heading_text("`graphprox` CLI")) == "graphprox-cli")
    s = Slugger()
    check("duplicate headings", [s.add("Root"), s.add("Root"), s.add("Root")] == ["root", "root-1", "root-2"])
    check("headings skip code fences",
          headings(["# A", "```sh", "# not a heading", "```", "## B `c`"]) == [(1, "A"), (2, "B c")])

    readme = "# Doc\n\n## Root\n\n## Configuration\n\ntext\n\n%s\nold\n%s\n\n## Later\n" % (BEGIN, END)
    expected, ref2 = build(SELF_TEST_PROTO.replace("message Root", "message RunConfig")
                           .replace("Root back", "RunConfig back"), readme, "R.md")
    check("README spliced", expected.startswith("# Doc\n\n## Root\n\n## Configuration\n\ntext\n\n" + BEGIN)
          and expected.endswith(END + "\n\n## Later\n") and "\nold\n" not in expected)
    check("anchor dedup against earlier headings", ref2.anchor["demo.v1.RunConfig"] == "runconfig")
    again, _ = build(SELF_TEST_PROTO.replace("message Root", "message RunConfig")
                     .replace("Root back", "RunConfig back"), expected, "R.md")
    check("idempotent", again == expected)
    try:
        build(SELF_TEST_PROTO, "# no markers\n")
        check("missing markers refused", False)
    except SetupError:
        check("missing markers refused", True)

    print("%d failure(s)" % len(failures))
    return 1 if failures else 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true",
                      help="exit 1 (with a diff) when README.md is not current or a field has no "
                           "comment, 2 when the markers are missing or the proto cannot be parsed")
    mode.add_argument("--print", action="store_true", help="write the generated part to stdout")
    mode.add_argument("--undocumented", action="store_true",
                      help="list the reachable fields without a comment in the proto")
    mode.add_argument("--self-test", action="store_true", help="check the parser on an inline proto")
    ap.add_argument("--proto", default=DEFAULT_PROTO, help="default: proto/config.proto")
    ap.add_argument("--readme", default=DEFAULT_README, help="default: README.md")
    args = ap.parse_args(argv)
    if args.self_test:
        return self_test()
    try:
        return run(args)
    except SetupError as e:
        print(str(e) if ": error: " in str(e) else "error: %s" % e, file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
