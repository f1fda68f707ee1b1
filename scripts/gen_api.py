#!/usr/bin/env python3
"""Everything that lists the calls of the C API, generated from include/lfd/lfd.h.

lfd.h is the hand-written specification: its `LFD_API` prototypes (with
parameter names and documentation) and the order of the `lfd_api` table's
slots (append-only; "end of version N" markers between versions). From them
this script writes:

  include/lfd/lfd.h                  the lfd_api struct's members, with the
                                     prototypes' types and parameter names
  sdk/capi/api_table_generated.inc   the table's initializer and per-version sizes
  tests/abi/liblfd.symbols           the exported symbols
  tests/abi/abi_slots_generated.h    the slot list the ABI tests check
  bindings/python/lfd/_constants.py    the header's constants
  bindings/python/lfd/_version.py      the package version (pyproject.toml reads it)
  bindings/python/lfd/_prototypes.py   the ctypes prototypes
  sdk/capi/liblfd.map                the linker version script: frozen calls
                                     under LFD_1, experimental ones under
                                     LFD_EXPERIMENTAL
  sdk/capi/liblfd_runtime.map        the version script of liblfd_runtime.so
                                     (the calls the header's " *   runtime:"
                                     lines name)
  tests/abi/liblfd_runtime.symbols   its exported symbols

Calls declared between `#ifdef LFD_EXPERIMENTAL_API` and its `#endif` are
experimental: exported, but without a table slot.

  scripts/gen_api.py           rewrite what differs
  scripts/gen_api.py --check   exit 1 naming every file that differs (ctest abi.api_generated)

To add a call: write its prototype in lfd.h, add a slot line
`  lfd_status (*NAME)();` after the last version marker (or a new marker for a
new ABI version), run this script and commit what it wrote.
"""
import os
import re
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
HEADER = os.path.join(ROOT, "include/lfd/lfd.h")
BEGIN = "typedef struct lfd_api {"
END = "} lfd_api;"
EXPERIMENTAL_BEGIN = "#ifdef LFD_EXPERIMENTAL_API"
EXPERIMENTAL_END = "#endif /* LFD_EXPERIMENTAL_API */"
MARKER = re.compile(r"/\* ---- end of version (\d+) \(lfd ([\d.]+)\) ---- \*/")


class ApiError(Exception):
    pass


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def split_params(params):
    params = " ".join(params.split())
    if params in ("", "void"):
        return []
    out = []
    for p in params.split(","):
        p = p.strip()
        m = re.match(r"^(.*?)(\w+)$", p)
        if not m or not m.group(1).strip():
            raise ApiError("cannot read parameter '%s'" % p)
        typ = " ".join(m.group(1).replace("*", " * ").split()).replace(" *", "*")
        out.append((typ, m.group(2)))
    return out


def experimental_names(text):
    """The calls declared in the header's experimental section."""
    if text.count(EXPERIMENTAL_BEGIN) != 1 or text.count(EXPERIMENTAL_END) != 1:
        raise ApiError("lfd.h must hold one '%s' ... '%s' section" % (EXPERIMENTAL_BEGIN,
                                                                      EXPERIMENTAL_END))
    begin, end = text.index(EXPERIMENTAL_BEGIN), text.index(EXPERIMENTAL_END)
    if end < begin or begin < text.index(END):
        raise ApiError("the experimental section must follow the lfd_api table")
    return parse_prototypes(text[begin:end])[1]


def runtime_names(text, protos):
    """The calls liblfd_runtime serves (the header's ' *   runtime:' lines)."""
    names = []
    for line in text.splitlines():
        m = re.match(r"^ \*   runtime: (.*)$", line)
        if m:
            names += m.group(1).split()
    if not names:
        raise ApiError("lfd.h names no runtime calls (' *   runtime: ...' lines)")
    for n in names:
        if n not in protos:
            raise ApiError("runtime call %s is not declared in lfd.h" % n)
    if len(set(names)) != len(names):
        raise ApiError("a runtime call is named twice")
    return names


def parse_prototypes(text):
    """name -> (return type, [(type, name)]) for every LFD_API function, in header order."""
    code = strip_comments(text)
    protos = {}
    order = []
    for m in re.finditer(r"LFD_API\s+([^;{}]*?)\b(lfd_\w+)\s*\(([^;{}]*?)\)\s*;", code, flags=re.S):
        ret = " ".join(m.group(1).replace("*", " * ").split()).replace(" *", "*")
        name = m.group(2)
        if name in protos:
            raise ApiError("%s is declared twice" % name)
        protos[name] = (ret, split_params(m.group(3)))
        order.append(name)
    return protos, order


def parse_slots(text):
    """[(slot name, abi version)] of the lfd_api struct, and the versions' lfd releases."""
    if text.count(BEGIN) != 1 or text.count(END) != 1:
        raise ApiError("lfd.h must hold one '%s ... %s'" % (BEGIN, END))
    body = text[text.index(BEGIN) + len(BEGIN):text.index(END)]
    slots, releases, version = [], {}, 1
    for line in body.splitlines():
        m = MARKER.search(line)
        if m:
            if int(m.group(1)) != version:
                raise ApiError("version marker %s out of order (expected %d)" % (m.group(1), version))
            releases[version] = m.group(2)
            version += 1
            continue
        m = re.search(r"\(\s*\*\s*(\w+)\s*\)", line)
        if m:
            slots.append((m.group(1), version))
    if version - 1 < 1:
        raise ApiError("the lfd_api struct has no version marker")
    return slots, releases, version - 1


def function_of(slot, protos):
    for cand in ("lfd_" + slot, "lfd_" + slot[:-3] if slot.endswith("_fn") else None):
        if cand and cand in protos:
            return cand
    raise ApiError("table slot '%s' has no prototype lfd_%s" % (slot, slot))


def c_params(params, names=True):
    if not params:
        return "void"
    return ", ".join("%s %s" % (t, n) if names else t for t, n in params)


def generate(text):
    protos, order = parse_prototypes(text)
    slots, releases, last_version = parse_slots(text)
    header_version = int(re.search(r"#define LFD_ABI_VERSION (\d+)", text).group(1))
    complete = last_version  # versions closed by a marker
    open_slots = [s for s, v in slots if v > complete]
    if open_slots:
        raise ApiError("slots after the last version marker: %s (add 'end of version %d')" % (
            ", ".join(open_slots), complete + 1))
    if header_version != complete:
        raise ApiError("LFD_ABI_VERSION is %d but the table's last marker is version %d" % (
            header_version, complete))
    fn_of = {}
    for s, _ in slots:
        f = function_of(s, protos)
        if f in fn_of.values():
            raise ApiError("%s has two table slots" % f)
        fn_of[s] = f
    experimental = experimental_names(text)
    for f in experimental:
        if f in fn_of.values():
            raise ApiError("%s is experimental but has a table slot" % f)
    missing = [f for f in order if f not in fn_of.values() and f != "lfd_get_api"
               and f not in experimental]
    if missing:
        raise ApiError("calls without a table slot: %s" % ", ".join(missing))

    # The struct body.
    lines = ["  uint32_t struct_size; /* sizeof the table the library filled */",
             "  uint32_t abi_version; /* version of this table */"]
    prev = 1
    for s, v in slots:
        if v != prev:
            lines.append("  /* ---- end of version %d (lfd %s) ---- */" % (prev, releases[prev]))
            prev = v
        ret, params = protos[fn_of[s]]
        lines.append("  %s (*%s)(%s);" % (ret, s, c_params(params)))
    lines.append("  /* ---- end of version %d (lfd %s) ---- */" % (prev, releases[prev]))
    body = "\n".join(lines) + "\n"
    start = text.index(BEGIN) + len(BEGIN)
    new_header = text[:start] + "\n" + body + text[text.index(END):]

    # Per version: slot count, byte size (LP64: two 32-bit fields, then pointers).
    counts = {v: sum(1 for _, w in slots if w <= v) for v in range(1, complete + 1)}
    gen = "// Generated by scripts/gen_api.py from include/lfd/lfd.h; do not edit.\n"
    inc = [gen.rstrip(), "// The table's initializer, in slot order, and each version's size.",
           "#define LFD_API_TABLE_ENTRIES \\"]
    inc += ["  %s,%s" % (fn_of[s], " \\" if i + 1 < len(slots) else "") for i, (s, _) in
            enumerate(slots)]
    inc += ["", "namespace lfd::capi {",
            "constexpr uint32_t kApiVersions = %d;" % complete,
            "// kApiSize[v]: sizeof the version-v table (index 0 unused).",
            "constexpr size_t kApiSize[%d] = {0, %s};" % (complete + 1, ", ".join(
                "8 + %d * sizeof(void*)" % counts[v] for v in range(1, complete + 1))),
            "}  // namespace lfd::capi", ""]
    for v in range(2, complete + 1):
        first = next(s for s, w in slots if w == v)
        inc.append("static_assert(offsetof(lfd_api, %s) == lfd::capi::kApiSize[%d], "
                   "\"version %d's slots must follow version %d's\");" % (first, v - 1, v, v - 1))
    inc.append("static_assert(sizeof(lfd_api) == lfd::capi::kApiSize[%d], \"lfd_api size\");" % complete)
    api_inc = "\n".join(inc) + "\n"

    symbols = "\n".join(sorted(order)) + "\n"

    abi = ["/* Generated by scripts/gen_api.py from include/lfd/lfd.h; do not edit. */",
           "#ifndef LFD_TESTS_ABI_ABI_SLOTS_GENERATED_H_",
           "#define LFD_TESTS_ABI_ABI_SLOTS_GENERATED_H_", "",
           "/* Size in bytes of each version's function table and its last slot. */"]
    for v in range(1, complete + 1):
        lastv = [s for s, w in slots if w == v][-1]
        abi.append("#define LFD_ABI_V%d_TABLE_SIZE %d" % (v, 8 + 8 * counts[v]))
        abi.append("#define LFD_ABI_V%d_LAST_SLOT %s" % (v, lastv))
    abi += ["", "/* T(slot, function, byte offset) for every slot, in table order. */",
            "#define LFD_ABI_API_SLOTS(T) \\"]
    abi += ["  T(%s, %s, %d)%s" % (s, fn_of[s], 8 + 8 * i, " \\" if i + 1 < len(slots) else "")
            for i, (s, _) in enumerate(slots)]
    abi += ["", "#endif /* LFD_TESTS_ABI_ABI_SLOTS_GENERATED_H_ */", ""]
    abi_h = "\n".join(abi)

    mapfile = ["/* Generated by scripts/gen_api.py from include/lfd/lfd.h; do not edit.",
               "   Only the C ABI is exported; everything else (including the libstdc++",
               "   template instances Eigen and the STL leave behind) stays local. The",
               "   calls of the header's experimental section carry their own version",
               "   node, so that hosts and abidiff can tell them from the frozen ones. */",
               "LFD_1 {", "  global:", "    lfd_*;", "  local:", "    *;", "};", ""]
    if experimental:
        mapfile += ["LFD_EXPERIMENTAL {", "  global:"] + ["    %s;" % f for f in experimental]
        mapfile += ["} LFD_1;", ""]
    runtime = runtime_names(text, protos)
    runtime_map = ["/* Generated by scripts/gen_api.py from include/lfd/lfd.h; do not edit.",
                   "   liblfd_runtime.so exports the calls the header's runtime lines name,",
                   "   under the same version node as liblfd.so. */",
                   "LFD_1 {", "  global:"] + ["    %s;" % n for n in runtime] + \
                  ["  local:", "    *;", "};", ""]
    py_consts, py_protos = python_modules(text, protos, order, experimental)
    return {
        os.path.join(ROOT, "sdk/capi/liblfd_runtime.map"): "\n".join(runtime_map),
        os.path.join(ROOT, "tests/abi/liblfd_runtime.symbols"): "\n".join(sorted(runtime)) + "\n",
        os.path.join(ROOT, "sdk/capi/liblfd.map"): "\n".join(mapfile),
        HEADER: new_header,
        os.path.join(ROOT, "sdk/capi/api_table_generated.inc"): api_inc,
        os.path.join(ROOT, "tests/abi/liblfd.symbols"): symbols,
        os.path.join(ROOT, "tests/abi/abi_slots_generated.h"): abi_h,
        os.path.join(ROOT, "bindings/python/lfd/_constants.py"): py_consts,
        os.path.join(ROOT, "bindings/python/lfd/_prototypes.py"): py_protos,
        os.path.join(ROOT, "bindings/python/lfd/_version.py"): python_version(text),
    }


def python_version(text):
    """The package version (pyproject.toml reads it statically), lfd.h's."""
    v = [re.search(r"^#define LFD_VERSION_%s (\d+)" % k, text, flags=re.M).group(1)
         for k in ("MAJOR", "MINOR", "PATCH")]
    return "\n".join(['"""Generated by scripts/gen_api.py from include/lfd/lfd.h; do not edit.',
                      "", "The package's version: lfd.h's, which CMakeLists.txt's project() version",
                      'matches (a test checks)."""', "", '__version__ = "%s"' % ".".join(v), ""])


# C types of the header -> ctypes expressions of bindings/python/lfd/_native.py.
STRUCTS = {"struct lfd_dataset_info": "DatasetInfoStruct", "lfd_level_info": "LevelInfoStruct",
           "lfd_episode_info": "EpisodeInfoStruct", "struct lfd_env_info": "EnvInfoStruct",
           "lfd_env_callbacks": "EnvCallbacksStruct", "lfd_record_options": "RecordOptionsStruct",
           "lfd_train_report": "TrainReportStruct", "struct lfd_policy_info": "PolicyInfoStruct",
           "lfd_eval_result": "EvalResultStruct", "lfd_progress": "ProgressStruct",
           "lfd_eval_options": "EvalOptionsStruct", "lfd_boost_options": "BoostOptionsStruct",
           "lfd_boost_result": "BoostResultStruct", "lfd_import_options": "ImportOptionsStruct"}
SCALARS = {"lfd_status": "_S", "int32_t": "i32", "uint32_t": "u32", "uint64_t": "u64",
           "size_t": "_sz", "float": "ctypes.c_float", "double": "ctypes.c_double",
           "const char*": "_cp", "const char* const*": "ctypes.POINTER(_cp)", "char*": "ctypes.c_char_p", "float*": "c_float_p",
           "const float*": "c_float_p", "double*": "c_double_p", "const double*": "c_double_p",
           "uint32_t*": "c_uint32_p", "uint8_t*": "c_uint8_p", "size_t*": "c_size_t_p", "void*": "_vp",
           "const void*": "_vp", "lfd_progress_fn": "PROGRESS_FN", "lfd_log_fn": "LOG_FN",
           "const lfd_api*": "_vp", "void": "None"}


def ctype(t):
    if t in SCALARS:
        return SCALARS[t]
    base = t.replace("const ", "")
    if base.endswith("**") and base[:-2].startswith("lfd_"):
        return "c_handle_p"
    if base.endswith("*") and base[:-1] in STRUCTS:
        return "ctypes.POINTER(%s)" % STRUCTS[base[:-1]]
    if base.endswith("*") and base[:-1].startswith("lfd_"):
        return "c_handle"
    raise ApiError("no ctypes mapping for C type '%s'" % t)


def python_modules(text, protos, order, experimental):
    consts = []
    for m in re.finditer(r"^#define LFD_(\w+) (0x[0-9a-fA-F]+u?|\d+)\b", text, flags=re.M):
        name, value = m.group(1), m.group(2).rstrip("u")
        if name.startswith("E_") or name in ("OK",) or name.split("_")[0] in (
                "SPACE", "END", "ACT", "LOG", "VERSION", "ABI", "NAME", "ITER", "LIST", "FORMAT",
                "PROGRESS", "RENDER"):
            consts.append("%s = %s" % (name, value))
    head = ['"""Generated by scripts/gen_api.py from include/lfd/lfd.h; do not edit.', ""]
    constants = head + ["The header's constants (LFD_ prefix dropped).", '"""', ""] + consts + [""]
    lines = head + ["The ctypes prototype of every call, in header order.", '"""', "",
                    "import ctypes", "", "from ._ctypes_types import *  # noqa: F401,F403", "",
                    "# name -> (restype, argtypes)", "PROTOTYPES = {"]
    tail = ["}", "", "# Calls of the header's experimental section (not frozen; see lfd.h).",
            "EXPERIMENTAL = {%s}" % ", ".join('"%s"' % f for f in experimental), ""]
    for name in order:
        if name == "lfd_get_api":
            continue  # the dlopen entry point; ctypes binds every call by name
        ret, params = protos[name]
        args = ", ".join(ctype(t) for t, _ in params)
        lines.append('    "%s": (%s, [%s]),' % (name, ctype(ret), args))
    lines += tail
    return "\n".join(constants), "\n".join(lines)


def main():
    check = "--check" in sys.argv[1:]
    try:
        text = open(HEADER, encoding="utf-8").read()
        files = generate(text)
    except ApiError as e:
        print("gen_api: %s" % e, file=sys.stderr)
        return 1
    stale = []
    for path, content in files.items():
        old = open(path, encoding="utf-8").read() if os.path.exists(path) else None
        if old != content:
            stale.append(os.path.relpath(path, ROOT))
            if not check:
                with open(path, "w", encoding="utf-8") as f:
                    f.write(content)
    if check and stale:
        print("gen_api: out of date with include/lfd/lfd.h (run scripts/gen_api.py): %s"
              % ", ".join(stale), file=sys.stderr)
        return 1
    if not check:
        print("gen_api: %s" % ("wrote " + ", ".join(stale) if stale else "everything up to date"))
    else:
        print("gen_api: every generated file matches include/lfd/lfd.h")
    return 0


if __name__ == "__main__":
    sys.exit(main())
