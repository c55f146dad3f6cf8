"""Readers of the three descriptions of the tetmesh ABI, for the binding tests:
the C header (functions, struct fields, version macros), the Fortran bind(C) interfaces and
the Python ctypes prototype table. Each signature is reduced to argument classes so that the
three can be compared:

    "i32" "i64" "int" "f64" "size"   a value of that C type
    "ptr"                            anything passed as an address (pointers, arrays, strings,
                                     handles, function pointers, Fortran by-reference dummies)
    None                             no return value (void, a Fortran subroutine)

Plain text parsing, standard library only: the tests run without numpy or the library.
"""

import ast
import os
import re

# ---- C header ----

_C_VALUE_TYPES = {"int64_t": "i64", "int32_t": "i32", "int": "int", "double": "f64",
                  "size_t": "size"}


def strip_c_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def find_header(include_dirs):
    """The first tetmesh.h in include_dirs (a list of folders)."""
    for d in include_dirs:
        path = os.path.join(d, "tetmesh.h")
        if d and os.path.isfile(path):
            return path
    raise FileNotFoundError("no tetmesh.h in %s" % (include_dirs,))


def _c_class(decl, enums):
    """Argument class of one C parameter or return type ("const int64_t* x" -> "ptr")."""
    decl = decl.strip()
    if "*" in decl or "[" in decl:
        return "ptr"
    words = [w for w in re.findall(r"\w+", decl) if w not in ("const", "struct", "enum")]
    if not words or words == ["void"]:
        return None
    type_name = words[0]
    if type_name.endswith("_fn"):  # typedef'd function pointers
        return "ptr"
    if type_name in enums:  # enums travel as int
        return "int"
    if type_name in _C_VALUE_TYPES:
        return _C_VALUE_TYPES[type_name]
    raise ValueError("unknown C type in %r" % decl)


def header_functions(text):
    """{name: (return class, [argument classes])} of every TETMESH_API function."""
    code = strip_c_comments(text)
    enums = set(re.findall(r"typedef\s+enum\s+\w*\s*\{[^}]*\}\s*(\w+)\s*;", code))
    declared = re.findall(r"TETMESH_API\s+([^;{}()]*?)\b(tetmesh_\w+)\s*\(([^()]*)\)\s*;", code)
    functions = {}
    for ret, name, params in declared:
        params = params.strip()
        args = [] if params in ("", "void") else [_c_class(p, enums) for p in params.split(",")]
        functions[name] = (_c_class(ret, enums), args)
    # Every use of the macro outside its own #define must have been understood.
    uses = len(re.findall(r"\bTETMESH_API\b", re.sub(r"#\s*define[^\n]*", " ", code)))
    if uses != len(functions):
        raise ValueError("the header has %d TETMESH_API declarations, the parser read %d: %s"
                         % (uses, len(functions), sorted(functions)))
    return functions


def header_struct_fields(text, struct):
    """Field names of `typedef struct X {...} X;` in declaration order."""
    code = strip_c_comments(text)
    m = re.search(r"typedef\s+struct\s+%s\s*\{(.*?)\}\s*%s\s*;" % (struct, struct), code, re.S)
    if not m:
        raise ValueError("no struct %s in the header" % struct)
    names = []
    for decl in m.group(1).split(";"):
        decl = decl.strip()
        if not decl:
            continue
        pieces = decl.split(",")
        first = re.findall(r"(\w+)\s*(?:\[[^\]]*\])?\s*$", pieces[0])
        names.append(first[0])
        for piece in pieces[1:]:
            names.append(re.sub(r"[\s*]|\[[^\]]*\]", "", piece))
    return names


def header_version(text):
    """(MAJOR, MINOR, PATCH) of the #define TETMESH_VERSION_* lines."""
    parts = {}
    for key, value in re.findall(r"#\s*define\s+TETMESH_VERSION_(MAJOR|MINOR|PATCH)\s+(\d+)\b", text):
        parts[key] = int(value)
    if len(parts) != 3:
        raise ValueError("the header lacks TETMESH_VERSION_MAJOR/MINOR/PATCH: %s" % parts)
    return parts["MAJOR"], parts["MINOR"], parts["PATCH"]


# ---- Fortran interfaces ----

_F_VALUE_KINDS = {"c_int64_t": "i64", "c_int32_t": "i32", "c_int": "int", "c_double": "f64",
                  "c_size_t": "size", "c_ptr": "ptr", "c_funptr": "ptr"}


def _fortran_lines(text):
    """Free-form source with comments removed and & continuations joined."""
    lines = []
    for line in text.splitlines():
        out, quote = [], None
        for ch in line:  # drop "! comment", but not a ! inside a string
            if quote:
                quote = None if ch == quote else quote
            elif ch in "'\"":
                quote = ch
            elif ch == "!":
                break
            out.append(ch)
        lines.append("".join(out).rstrip())
    joined = re.sub(r"&\s*\n\s*&?", " ", "\n".join(lines))
    return joined.splitlines()


def _fortran_decl_class(decl):
    """Argument class of a dummy declaration ("integer(c_int64_t), value")."""
    kind = re.search(r"\(\s*(?:kind\s*=\s*)?(c_\w+)\s*\)", decl, re.I)
    if not re.search(r"\bvalue\b", decl, re.I):
        return "ptr"  # by reference: an address in C
    if not kind or kind.group(1).lower() not in _F_VALUE_KINDS:
        raise ValueError("unknown Fortran value type in %r" % decl)
    return _F_VALUE_KINDS[kind.group(1).lower()]


def fortran_bindings(texts):
    """{C name: (return class, [argument classes])} of every interface with
    bind(C, name="...") in the given Fortran sources."""
    bound = {}
    for text in texts:
        lines = _fortran_lines(text)
        i = 0
        while i < len(lines):
            m = re.match(r"\s*(function|subroutine)\s+(\w+)\s*\(([^)]*)\)\s*(?:result\s*\(\s*(\w+)\s*\))?"
                         r"\s*bind\s*\(\s*c\s*,\s*name\s*=\s*[\"'](\w+)[\"']\s*\)", lines[i], re.I)
            if not m:
                i += 1
                continue
            kind, proc, dummies, result, c_name = m.groups()
            dummies = [d.strip().lower() for d in dummies.split(",") if d.strip()]
            result = (result or proc).lower()
            decls = {}
            i += 1
            while not re.match(r"\s*end\s*(function|subroutine)\b", lines[i], re.I):
                d = re.match(r"\s*([^:]+?)\s*::\s*(.+)$", lines[i])
                if d and not re.match(r"\s*import\b", lines[i], re.I):
                    for name in re.sub(r"\([^)]*\)", "", d.group(2)).split(","):
                        decls[name.strip().lower()] = d.group(1)
                i += 1
            missing = [d for d in dummies if d not in decls]
            if missing:
                raise ValueError("%s: no declaration of %s" % (c_name, ", ".join(missing)))
            ret = None if kind.lower() == "subroutine" else _fortran_value_or_ptr(decls[result])
            bound[c_name] = (ret, [_fortran_decl_class(decls[d]) for d in dummies])
    return bound


def _fortran_value_or_ptr(decl):
    """Class of a function result: results are values (type(c_ptr) is an address)."""
    kind = re.search(r"\(\s*(?:kind\s*=\s*)?(c_\w+)\s*\)", decl, re.I)
    if not kind or kind.group(1).lower() not in _F_VALUE_KINDS:
        raise ValueError("unknown Fortran result type %r" % decl)
    return _F_VALUE_KINDS[kind.group(1).lower()]


# ---- Python ctypes prototypes ----

_PY_VALUE_NAMES = {"c_int64": "i64", "c_int32": "i32", "c_int": "int", "c_double": "f64",
                   "c_size_t": "size"}


def _py_class(node):
    if isinstance(node, ast.Constant) and node.value is None:
        return None
    if isinstance(node, ast.Name) and node.id in _PY_VALUE_NAMES:
        return _PY_VALUE_NAMES[node.id]
    if isinstance(node, ast.Attribute) and node.attr in _PY_VALUE_NAMES:
        return _PY_VALUE_NAMES[node.attr]
    return "ptr"  # P(...), c_void_p, c_char_p, handle_p, LOG_FN, ...


def python_prototypes(text):
    """{name: (return class, [argument classes])} of the _PROTOTYPES dict in _lib.py."""
    for node in ast.walk(ast.parse(text)):
        if (isinstance(node, ast.Assign) and len(node.targets) == 1
                and isinstance(node.targets[0], ast.Name) and node.targets[0].id == "_PROTOTYPES"):
            out = {}
            for key, value in zip(node.value.keys, node.value.values):
                restype, argtypes = value.elts
                out[key.value] = (_py_class(restype), [_py_class(a) for a in argtypes.elts])
            return out
    raise ValueError("no _PROTOTYPES = {...} in the Python binding")


# ---- probe programs (c_probe.c, fortran_probe.f90) ----

def read_probe(output):
    """({(struct, field): (offset, size)}, {struct: size}, version tuple) of a probe's output."""
    layout, sizes, version = {}, {}, None
    for line in output.splitlines():
        words = line.split()
        if not words:
            continue
        if words[0] == "layout" and len(words) == 5:
            layout[(words[1], words[2])] = (int(words[3]), int(words[4]))
        elif words[0] == "sizeof" and len(words) == 3:
            sizes[words[1]] = int(words[2])
        elif words[0] == "version" and len(words) == 4:
            version = (int(words[1]), int(words[2]), words[3])
        else:
            raise ValueError("unexpected probe line %r" % line)
    return layout, sizes, version
