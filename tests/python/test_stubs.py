"""The hand-written stubs name every class and function of the compiled module, and every
method and property of each class (so editors complete what exists, and nothing that does not).
A class has what its bases have: the bound base Law, or a stub-only base (a leading underscore,
e.g. _TrackingLaw) that holds what several classes share."""
import ast
import os

import passivearm
from passivearm import _passivearm


def stub_tree():
    path = os.path.join(os.path.dirname(passivearm.__file__), "_passivearm.pyi")
    with open(path) as f:
        return ast.parse(f.read())


def own_members(node):
    members = {m.name for m in node.body
               if isinstance(m, ast.FunctionDef) and not m.name.startswith("_")}
    return members | {m.target.id for m in node.body if isinstance(m, ast.AnnAssign)}


def members_with_bases(node, stubbed):
    members = own_members(node)
    for base in node.bases:
        if isinstance(base, ast.Name) and base.id in stubbed:
            members |= members_with_bases(stubbed[base.id], stubbed)
    return members


def test_stubs_cover_the_module():
    tree = stub_tree()
    stubbed = {n.name: n for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    bases = {name for name in stubbed if name.startswith("_") and
             isinstance(stubbed[name], ast.ClassDef)}
    public = {name for name in dir(_passivearm) if not name.startswith("__")}
    assert public - {"__version__"} == set(stubbed) - bases
    for name, node in stubbed.items():
        if not isinstance(node, ast.ClassDef) or name == "ConfigError" or name in bases:
            continue
        members = members_with_bases(node, stubbed)
        bound = {m for m in dir(getattr(_passivearm, name)) if not m.startswith("_")}
        assert bound == members, name
