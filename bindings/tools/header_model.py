"""The parts of include/decayfab.h both binding generators read (standard library only): the
header without comments, its opaque handle types, callback typedefs and transparent structs.
It knows the header's regular cbindgen style; bindings/python/tests/header.py parses the
header independently to check the generated output."""

import re


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


# A documentation comment right above a declaration: a /** ... */ (or /* ... */) block, or
# a run of // lines (either style of cbindgen's output), then the line declaring `decayfab_x`
# (a function) or `#define DECAYFAB_X`.
_DOC_THEN_NAME = re.compile(
    r"(/\*(?:(?!\*/).)*\*/[ \t]*\n|(?:^[ \t]*//[^\n]*\n)+)"
    r"(?:#define[ \t]+(DECAYFAB_\w+)|[\w \t\*]*?\b(decayfab_\w+)\()",
    flags=re.S | re.M,
)


def _comment_lines(comment):
    """The text lines of one comment, without the comment markers and the leading ``*``."""
    comment = comment.strip()
    if comment.startswith("/*"):
        body = comment[2:-2].lstrip("*")
        lines = body.split("\n")
        out = [re.sub(r"^[ \t]*\*[ \t]?", "", line).rstrip() for line in lines]
    else:
        out = [re.sub(r"^[ \t]*//[ \t]?", "", line).rstrip() for line in comment.split("\n")]
    while out and not out[0].strip():
        out.pop(0)
    while out and not out[-1].strip():
        out.pop()
    return out


def doc_comments(header_text):
    """{name: [doc line, ...]} of every function and DECAYFAB_ macro that has a documentation
    comment right above it, in either comment style."""
    docs = {}
    for m in _DOC_THEN_NAME.finditer(header_text):
        docs[m.group(2) or m.group(3)] = _comment_lines(m.group(1))
    return docs


class HeaderModel:
    """``text``: the header without comments; ``opaque``: the handle type names;
    ``callbacks``: (return type, name, parameters) of each callback typedef; ``structs``:
    (name, [(c_type, field), ...]) of each transparent struct, in header order."""

    def __init__(self, header_text):
        self.text = strip_comments(header_text)
        #: {function or macro name: its documentation lines}
        self.docs = doc_comments(header_text)
        self.opaque = set(re.findall(r"typedef struct (decayfab_\w+) \1;", self.text))
        self.callbacks = re.findall(r"typedef (\w+) \(\*(decayfab_\w+)\)\(([^)]*)\);", self.text)
        self.structs = []
        for name, body in re.findall(r"typedef struct (decayfab_\w+) \{(.*?)\} \1;", self.text, flags=re.S):
            fields = []
            for decl in body.split(";"):
                decl = " ".join(decl.replace("*", " * ").split())
                if decl:
                    c_type, field = decl.rsplit(" ", 1)
                    fields.append((c_type, field))
            self.structs.append((name, fields))
        self.struct_names = {n for n, _f in self.structs}


#: One function declaration of the header: return type, name, parameters.
FUNCTION_DECLARATION = re.compile(r"([A-Za-z_][\w \*]*?)\s*\b(decayfab_\w+)\(([^)]*)\);", flags=re.S)


def function_declarations(header_text):
    """(return type, name, parameter text) of every function, in header order."""
    body = strip_comments(header_text).split('extern "C" {', 1)[1]
    return [(" ".join(r.split()), n, p) for r, n, p in FUNCTION_DECLARATION.findall(body)]


def function_names(header_text):
    """The names of every function of the header, in header order."""
    return [n for _r, n, _p in function_declarations(header_text)]
