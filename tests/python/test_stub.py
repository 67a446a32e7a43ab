"""The type stub (videt/_videt.pyi) says what the module has: every public name, and for each
function and method the parameters it takes, with the defaults it has."""
import ast
import inspect
import pathlib

import videt

STUB = pathlib.Path(videt.__file__).with_name("_videt.pyi")


def runtime_parameters(function):
    """[(name, default text or None)] from pybind11's signature line, without self and *."""
    line = function.__doc__.splitlines()[0]
    inner, depth, parts, current = line[line.index("(") + 1:line.rindex(") ->")], 0, [], ""
    for c in inner:
        depth += c in "([{"
        depth -= c in ")]}"
        if c == "," and depth == 0:
            parts.append(current)
            current = ""
        else:
            current += c
    parts.append(current)
    out = []
    for part in (p.strip() for p in parts):
        name = part.split(":")[0].strip()
        if name in ("self", "*", ""):
            continue
        out.append((name, part.split(" = ", 1)[1] if " = " in part else None))
    return out


def stub_parameters(node):
    a = node.args
    names = [x.arg for x in a.args + a.kwonlyargs if x.arg != "self"]
    positional = [x.arg for x in a.args if x.arg != "self"]
    defaults = dict(zip(positional[len(positional) - len(a.defaults):], a.defaults))
    defaults.update({x.arg: d for x, d in zip(a.kwonlyargs, a.kw_defaults) if d is not None})
    return [(n, ast.literal_eval(defaults[n]) if n in defaults else None) for n in names]


def test_the_stub_matches_the_module():
    tree = ast.parse(STUB.read_text())
    top = {n.name: n for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    assert set(videt.__all__) <= set(top), set(videt.__all__) - set(top)
    checked = 0
    for name in videt.__all__:
        obj, node = getattr(videt, name), top[name]
        if isinstance(node, ast.FunctionDef):
            pairs = [(obj, node)]
        else:
            members = {n.name: n for n in node.body if isinstance(n, ast.FunctionDef)}
            runtime = {k for k, v in vars(obj).items() if not k.startswith("_") or k == "__init__"}
            if issubclass(obj, BaseException):
                continue
            assert runtime - {"__init__"} <= set(members), (name, runtime - set(members))
            pairs = [(getattr(obj, k), members[k]) for k in members
                     if not isinstance(inspect.getattr_static(obj, k), property)]
        for function, stub in pairs:
            expected = runtime_parameters(function)
            got = stub_parameters(stub)
            assert [n for n, _ in got] == [n for n, _ in expected], (name, stub.name)
            for (n, default), (_, text) in zip(got, expected):
                if text is not None:
                    assert default == ast.literal_eval(text), (name, stub.name, n)
            checked += 1
    assert checked >= 20


def test_the_package_has_the_stub_and_py_typed():
    assert STUB.exists() and STUB.with_name("py.typed").exists()
