#!/usr/bin/python3
"""The ROS 2 profile's IDL kept in step with the ROS 2 interface definitions (issue 16).

usage: ros2_interfaces_test.py SOURCE_DIR

Parses every .msg, .srv and .action of situate_msgs (deploy/ros2/situate_msgs, what a ROS 2
workspace builds with colcon) and of the standard interfaces the profile uses
(deploy/ros2/reference), and the IDL idlc compiles (schemas/ros2/*.idl), and checks that each
interface has its struct in the IDL, named as rosidl names it for DDS (P::msg::dds_::T_; an
action's P::action::dds_::A_Goal_, A_Result_, A_Feedback_, A_SendGoal_Request_, ...; a
service's P::srv::dds_::S_Request_, S_Response_) with the same fields, of the same types, in
the same order; a service's and an action's requests and replies begin with rmw_cyclonedds_cpp's
request header (client_guid, sequence_number). No IDL struct is left without its interface.

An interface of one ROS 2 distribution (<package>.<Interface>.<distro>.<ext>: Nav2's
NavigateToPose of Humble and of Iron) has in the IDL only the structs that differ from the
default one's (Jazzy's), in a module named after the distribution (P::action::dds_::humble::...);
the others must be the same as the default's. An empty message (std_msgs/Empty) has the one member
rosidl gives it.
"""
import glob
import os
import re
import sys
import xml.etree.ElementTree as ET

PRIMITIVES = {
    "bool": "boolean", "byte": "octet", "char": "uint8", "uint8": "uint8", "int8": "int8",
    "int16": "short", "uint16": "unsigned short", "int32": "long", "uint32": "unsigned long",
    "int64": "long long", "uint64": "unsigned long long", "float32": "float", "float64": "double",
    "string": "string",
}
HEADER = [("unsigned long long", "client_guid"), ("long long", "sequence_number")]
UUID = "unique_identifier_msgs::msg::dds_::UUID_"
TIME = "builtin_interfaces::msg::dds_::Time_"

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def parse_fields(text, package):
    """[(idl type, name)] of a .msg section, constants and comments left out."""
    fields = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        if "=" in line:
            continue  # a constant: TYPE NAME=VALUE
        parts = line.split()
        kind, name = parts[0], parts[1]  # a default value may follow
        array = re.match(r"^(.*)\[(\d*)\]$", kind)
        base = array.group(1) if array else kind
        if base in PRIMITIVES:
            idl = PRIMITIVES[base]
        else:
            pkg, typ = base.split("/") if "/" in base else (package, base)
            idl = "%s::msg::dds_::%s_" % (pkg, typ)
        if array and array.group(2):
            idl = "%s[%s]" % (idl, array.group(2))
        elif array:
            idl = "sequence<%s>" % idl
        fields.append((idl, name))
    # rosidl gives an empty message one member (C and IDL allow no empty struct).
    return fields or [("uint8", "structure_needs_at_least_one_member")]


def expected_structs(path):
    """{scoped IDL name: fields} for one interface file."""
    name = os.path.basename(path)
    stem, ext = os.path.splitext(name)
    if stem.count(".") == 2:  # <package>.<Interface>.<distro>.<ext>: see distro_structs
        package, interface, _ = stem.split(".")
    elif "." in stem:  # deploy/ros2/reference/<package>.<Interface>.<ext>
        package, interface = stem.split(".")
    else:  # deploy/ros2/situate_msgs/<msg|action>/<Interface>.<ext>
        package, interface = "situate_msgs", stem
    with open(path) as f:
        sections = [parse_fields(s, package) for s in re.split(r"^---\s*$", f.read(), flags=re.M)]
    if ext == ".msg":
        return {"%s::msg::dds_::%s_" % (package, interface): sections[0]}
    if ext == ".srv":
        scope = "%s::srv::dds_::%s_" % (package, interface)
        # A service's fields name its own package's types without the package.
        return {scope + "Request_": HEADER + sections[0], scope + "Response_": HEADER + sections[1]}
    scope = "%s::action::dds_::%s_" % (package, interface)
    return {
        scope + "Goal_": sections[0],
        scope + "Result_": sections[1],
        scope + "Feedback_": sections[2],
        scope + "SendGoal_Request_": HEADER + [(UUID, "goal_id"), (scope + "Goal_", "goal")],
        scope + "SendGoal_Response_": HEADER + [("boolean", "accepted"), (TIME, "stamp")],
        scope + "GetResult_Request_": HEADER + [(UUID, "goal_id")],
        scope + "GetResult_Response_": HEADER + [("int8", "status"), (scope + "Result_", "result")],
        scope + "FeedbackMessage_": [(UUID, "goal_id"), (scope + "Feedback_", "feedback")],
    }


def distro_structs(path, expected):
    """{scoped IDL name: fields} of a distribution's interface: the structs that differ from the
    default's (in `expected`), in the distribution's module; checks that the others are the same."""
    stem = os.path.splitext(os.path.basename(path))[0]
    distro = stem.split(".")[2]
    own = expected_structs(path)
    scope = next(iter(own)).rsplit("::", 1)[0]
    differ = {n for n, f in own.items() if expected.get(n) != f}
    # A struct holding one that differs differs too (GetResult_Response_ holds Result_).
    while True:
        more = {n for n, f in own.items() if n not in differ and any(t in differ for t, _ in f)}
        if not more:
            break
        differ |= more
    for name in sorted(set(own) - differ):
        check(True, "%s of %s is the default's" % (name, distro))
    moved = lambda n: "%s::%s::%s" % (scope, distro, n.rsplit("::", 1)[1]) if n in differ else n
    # The types inside the structs that moved name the moved ones.
    return {moved(n): [(moved(t), f) for t, f in own[n]] for n in sorted(differ)}


def parse_idl(text):
    """{scoped struct name: [(type, name)]}, typedefs of arrays resolved."""
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"#include[^\n]*", "", text)
    structs, typedefs, scope = {}, {}, []
    tokens = re.finditer(r"module\s+(\w+)\s*\{|struct\s+(\w+)\s*\{([^}]*)\}\s*;|typedef\s+([\w\s]+?)\s+(\w+)\[(\d+)\]\s*;|\}\s*;", text)
    for t in tokens:
        if t.group(1):
            scope.append(t.group(1))
        elif t.group(2):
            fields = []
            for decl in t.group(3).split(";"):
                decl = " ".join(decl.split())
                if not decl:
                    continue
                typ, name = decl.rsplit(" ", 1)
                typ = typ.replace(" >", ">").replace("< ", "<")
                fields.append((typedefs.get(typ, typ), name))
            structs["::".join(scope + [t.group(2)])] = fields
        elif t.group(4):
            base = t.group(4).strip()
            typedefs[t.group(5)] = "%s[%s]" % (base, t.group(6))
        else:
            scope.pop()
    return structs


def check_package_xml(src):
    """situate_msgs/package.xml depends on what its interfaces use: the packages of the types they
    name, action_msgs for its actions, and service_msgs (which Iron and later need for every
    service and action, and Humble does not have) on every distribution but Humble."""
    root = os.path.join(src, "deploy", "ros2", "situate_msgs")
    tree = ET.parse(os.path.join(root, "package.xml")).getroot()
    depends = {}  # package: condition ("" none)
    for tag in ("depend", "build_depend", "exec_depend"):
        for e in tree.findall(tag):
            depends[e.text.strip()] = e.get("condition", "")
    used = set()
    for path in glob.glob(os.path.join(root, "*", "*.*")):
        used |= set(re.findall(r"^\s*(\w+)/\w+", open(path).read(), flags=re.M))
    has_actions = bool(glob.glob(os.path.join(root, "action", "*.action")))
    has_services = has_actions or bool(glob.glob(os.path.join(root, "srv", "*.srv")))
    for pkg in sorted(used):
        check(pkg in depends, "situate_msgs/package.xml depends on %s (its interfaces use it)" % pkg)
    if has_actions:
        check(depends.get("action_msgs") == "", "situate_msgs/package.xml depends on action_msgs (its actions)")
    if has_services:
        cond = depends.get("service_msgs")
        check(cond is not None and re.sub(r"\s", "", cond) == "$ROS_DISTRO!=humble",
              "situate_msgs/package.xml depends on service_msgs but on Humble (%r)" % cond)


def main():
    src = sys.argv[1]
    idl = {}
    for path in sorted(glob.glob(os.path.join(src, "schemas", "ros2", "*.idl"))):
        with open(path) as f:
            idl.update(parse_idl(f.read()))
    check(len(idl) > 30, "the IDL has the profile's structs (%d)" % len(idl))
    interfaces = sorted(glob.glob(os.path.join(src, "deploy", "ros2", "reference", "*.*"))) + sorted(
        glob.glob(os.path.join(src, "deploy", "ros2", "situate_msgs", "*", "*.*")))
    interfaces = [p for p in interfaces if os.path.splitext(p)[1] in (".msg", ".srv", ".action")]
    check(len(interfaces) >= 29, "the interface definitions are found (%d)" % len(interfaces))
    expected = {}
    variants = [p for p in interfaces if os.path.basename(p).count(".") == 3]
    for path in [p for p in interfaces if p not in variants]:
        for name, fields in expected_structs(path).items():
            pkg = name.split("::")[0]
            # A .srv's unscoped types are its package's msgs (action_msgs/srv uses action_msgs/msg).
            expected[name] = [(t.replace("%s::srv::dds_::" % pkg, "%s::msg::dds_::" % pkg), n) for t, n in fields]
    for path in variants:
        expected.update(distro_structs(path, expected))
    check(len(variants) >= 2, "Humble's and Iron's NavigateToPose are there (%d)" % len(variants))
    for name, fields in sorted(expected.items()):
        got = idl.get(name)
        check(got is not None, "%s is in the IDL" % name)
        if got is not None:
            check(got == fields, "%s has the fields of its definition\n       IDL:        %r\n       definition: %r"
                  % (name, got, fields) if got != fields else "%s has the fields of its definition" % name)
    for name in sorted(set(idl) - set(expected)):
        check(False, "%s in the IDL has no ROS 2 definition" % name)
    cmake = open(os.path.join(src, "deploy", "ros2", "situate_msgs", "CMakeLists.txt")).read()
    for path in glob.glob(os.path.join(src, "deploy", "ros2", "situate_msgs", "*", "*.*")):
        rel = os.path.relpath(path, os.path.join(src, "deploy", "ros2", "situate_msgs"))
        check('"%s"' % rel in cmake, "situate_msgs/CMakeLists.txt generates %s" % rel)
    check_package_xml(src)
    if failures:
        sys.exit("%d check(s) failed" % len(failures))
    print("all %d interfaces in step" % len(expected))


if __name__ == "__main__":
    main()
