"""The hand-written stubs name every class and function of the compiled module, and every
method and property of each class (so editors complete what exists, and nothing that does not)."""
import ast
import os

import passivearm
from passivearm import _passivearm


def stub_tree():
    path = os.path.join(os.path.dirname(passivearm.__file__), "_passivearm.pyi")
    with open(path) as f:
        return ast.parse(f.read())


def test_stubs_cover_the_module():
    tree = stub_tree()
    stubbed = {n.name: n for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    public = {name for name in dir(_passivearm) if not name.startswith("__")}
    assert public - {"__version__"} == set(stubbed)
    for name, node in stubbed.items():
        if not isinstance(node, ast.ClassDef) or name == "ConfigError":
            continue
        members = {m.name for m in node.body
                   if isinstance(m, ast.FunctionDef) and not m.name.startswith("_")}
        members |= {m.target.id for m in node.body if isinstance(m, ast.AnnAssign)}
        bound = {m for m in dir(getattr(_passivearm, name)) if not m.startswith("_")}
        assert bound == members, name
