#!/usr/bin/env python3
"""The swarm_msgs ROS 2 interface package from idl/swarm.idl.

ROS 2 names the DDS type of message <T> of package swarm_msgs
swarm_msgs::msg::dds_::<T>_; the swarm's --ros2-names option registers the
types of idl/swarm.idl under those names (docs/interop.md). So the .msg files
here must generate exactly the IDL's layout: the same fields in the same order
with the same types and bounds. IDL enums have no .msg counterpart: they become
uint32 fields (an XCDR1 enum is a 32-bit integer) with one constant per value,
in the message of the field.

  msg_from_idl.py --write   (re)writes msg/*.msg from the IDL
  msg_from_idl.py --check   exits 1, naming the file, if a .msg file differs
                            from what the IDL gives (ctest: Ros2Msgs.MatchTheIdl)

Parses the subset of IDL that swarm.idl uses (modules, consts, enums, @final
structs, bounded sequences and strings); anything else is an error, so a new
construct in the IDL is noticed here rather than silently mistranslated.
"""
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
IDL = os.path.join(HERE, "..", "..", "idl", "swarm.idl")
MSG_DIR = os.path.join(HERE, "msg")

PRIMITIVES = {
    "double": "float64", "float": "float32", "boolean": "bool", "octet": "uint8", "char": "char",
    "int8": "int8", "uint8": "uint8", "int16": "int16", "uint16": "uint16", "int32": "int32", "uint32": "uint32",
    "int64": "int64", "uint64": "uint64", "short": "int16", "unsigned short": "uint16", "long": "int32",
    "unsigned long": "uint32", "long long": "int64", "unsigned long long": "uint64",
}


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def trailing_comments(text):
    """field name -> its // comment, per struct (for the .msg files' comments)."""
    out = {}
    struct = None
    for line in text.splitlines():
        m = re.match(r"\s*struct (\w+)", line)
        if m:
            struct = m.group(1)
            continue
        m = re.match(r"\s*[\w<>, :]+?\s(\w+);\s*//\s*(.*)$", line)
        if struct and m:
            out[(struct, m.group(1))] = m.group(2).strip()
    return out


def parse(text):
    body = strip_comments(text)
    enums, structs = {}, []
    for m in re.finditer(r"enum (\w+)\s*\{([^}]*)\}", body):
        enums[m.group(1)] = [v.strip() for v in m.group(2).split(",") if v.strip()]
    for m in re.finditer(r"(@\w+\s+)?struct (\w+)\s*\{([^}]*)\}", body):
        annotation, name, members = (m.group(1) or "").strip(), m.group(2), m.group(3)
        if annotation != "@final":
            raise SystemExit(f"msg_from_idl: struct {name} is not @final (the wire format needs it)")
        fields = []
        for decl in (d.strip() for d in members.split(";")):
            if not decl:
                continue
            fm = re.fullmatch(r"(.+?)\s+(\w+)", decl)
            if not fm:
                raise SystemExit(f"msg_from_idl: cannot read member '{decl}' of {name}")
            fields.append((fm.group(1).strip(), fm.group(2)))
        structs.append((name, fields))
    return enums, structs


def msg_type(idl_type, enums, struct_names):
    m = re.fullmatch(r"sequence<\s*(.+?)\s*,\s*(\d+)\s*>", idl_type)
    if m:
        return f"{msg_type(m.group(1), enums, struct_names)}[<={m.group(2)}]"
    m = re.fullmatch(r"string<\s*(\d+)\s*>", idl_type)
    if m:
        return f"string<={m.group(1)}"
    if idl_type == "string":
        return "string"
    if idl_type in PRIMITIVES:
        return PRIMITIVES[idl_type]
    if idl_type in enums:
        return "uint32"
    if idl_type in struct_names:
        return idl_type
    raise SystemExit(f"msg_from_idl: no .msg type for IDL type '{idl_type}'")


def render(enums, structs, comments):
    names = {n for n, _ in structs}
    files = {}
    for name, fields in structs:
        lines = [f"# swarm_msgs/{name}: generated from idl/swarm.idl by msg_from_idl.py --write; do not edit.",
                 "# The field comments are the IDL's (units, frames, equation numbers)."]
        for idl_type, field in fields:
            if idl_type in enums:
                lines.append(f"# {field}: IDL enum {idl_type} (an XCDR1 enum is 32 bits)")
                lines += [f"uint32 {value}={i}" for i, value in enumerate(enums[idl_type])]
        for idl_type, field in fields:
            note = comments.get((name, field))
            lines.append(f"{msg_type(idl_type, enums, names)} {field}" + (f"  # {note}" if note else ""))
        files[f"{name}.msg"] = "\n".join(lines) + "\n"
    return files


def main():
    if len(sys.argv) != 2 or sys.argv[1] not in ("--write", "--check"):
        print("usage: msg_from_idl.py --write | --check", file=sys.stderr)
        return 2
    text = open(IDL).read()
    enums, structs = parse(text)
    files = render(enums, structs, trailing_comments(text))
    if sys.argv[1] == "--write":
        os.makedirs(MSG_DIR, exist_ok=True)
        for old in os.listdir(MSG_DIR):
            if old.endswith(".msg") and old not in files:
                os.remove(os.path.join(MSG_DIR, old))
        for name, content in files.items():
            with open(os.path.join(MSG_DIR, name), "w") as f:
                f.write(content)
        print(f"msg_from_idl: wrote {len(files)} files to {MSG_DIR}")
        return 0
    present = sorted(f for f in os.listdir(MSG_DIR) if f.endswith(".msg"))
    bad = [f for f in present if f not in files] + [f for f in files if f not in present]
    for name, content in files.items():
        path = os.path.join(MSG_DIR, name)
        if os.path.exists(path) and open(path).read() != content:
            bad.append(name)
    if bad:
        print("msg_from_idl: ros2/swarm_msgs/msg differs from idl/swarm.idl in: " + ", ".join(sorted(set(bad))) +
              " (run ros2/swarm_msgs/msg_from_idl.py --write)", file=sys.stderr)
        return 1
    print(f"msg_from_idl: the {len(files)} .msg files match idl/swarm.idl")
    return 0


if __name__ == "__main__":
    sys.exit(main())
