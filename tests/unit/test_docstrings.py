"""Docstrings of the public API (issue 15, item 4), checked on the sources with ``ast`` (no imports).

For every public function, class and public method defined in a module of ``coaxrotor`` (name not
starting with ``_``):

* a docstring exists;
* every parameter (except ``self``/``cls``, ``*args``/``**kwargs``) is named in it; for a class the
  parameters are those of ``__init__`` (or the fields of a dataclass / NamedTuple) and may be named in
  the class docstring or in ``__init__``'s;
* a function with a ``return <value>`` (not ``None``) says what it returns: a numpydoc ``Returns``
  section or a sentence starting "Returns"/"Return" (a property is documented as the attribute it is,
  so it needs no "Returns");
* no docstring of the module (private ones included) points to "THEORY.md", which is not in the
  repository (point to docs/theory.md or to the paper's equation numbers);
* every function of a module named ``kernels.py`` names the equation of the paper it implements
  ("Eq. 12", "Eqs. 14-15") or says which kernel it serves ("serves ...", "helper of ...", "used by ...").

``NOT_YET_COVERED`` lists the modules others are documenting (an entry is a module name, or a prefix
ending in "." for a package that is being created); every other module must pass, including a new one.
A listed module that no longer exists is fine.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "src"
PACKAGE = SRC / "coaxrotor"

NOT_YET_COVERED = (
)

_RETURNS = re.compile(r"(?:^|\n)\s*Returns\s*\n\s*-{3,}|(?:^|[.!?:]\s+|\n\s*)Returns?\b")
_EQUATION = re.compile(r"\bEqs?\.\s*\(?[A-Z]?\d")
_SERVES = re.compile(r"\b(serves|helper (of|for|to)|used by)\b", re.IGNORECASE)
_SKIPPED_PARAMETERS = {"self", "cls"}


def is_covered(module: str, not_yet_covered=NOT_YET_COVERED) -> bool:
    """True unless ``module`` is listed (by name, or under a listed prefix ending in '.')."""
    for entry in not_yet_covered:
        if entry.endswith(".") and module.startswith(entry):
            return False
        if module == entry:
            return False
    return True


def _module_name(path: Path) -> str:
    parts = path.relative_to(SRC).with_suffix("").parts
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _parameters(fn: ast.FunctionDef | ast.AsyncFunctionDef) -> list[str]:
    a = fn.args
    names = [x.arg for x in (*a.posonlyargs, *a.args, *a.kwonlyargs)]
    return [n for n in names if n not in _SKIPPED_PARAMETERS]


def _decorator_names(node) -> set[str]:
    out = set()
    for d in node.decorator_list:
        d = d.func if isinstance(d, ast.Call) else d
        if isinstance(d, ast.Attribute):
            out.add(d.attr)
            if isinstance(d.value, ast.Name):
                out.add(f"{d.value.id}.{d.attr}")
        elif isinstance(d, ast.Name):
            out.add(d.id)
    return out


def _is_property(fn) -> bool:
    names = _decorator_names(fn)
    return bool(names & {"property", "cached_property", "setter", "deleter"})


def _returns_value(fn) -> bool:
    """A ``return <expr>`` (not None) in the function's own body (nested defs and lambdas excluded)."""
    stack = list(fn.body)
    while stack:
        node = stack.pop()
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda)):
            continue
        if isinstance(node, ast.Return) and node.value is not None:
            if not (isinstance(node.value, ast.Constant) and node.value.value is None):
                return True
        stack.extend(ast.iter_child_nodes(node))
    return False


def _class_fields(cls: ast.ClassDef) -> list[str] | None:
    """The constructor's fields of a dataclass or NamedTuple (None for another class)."""
    bases = {b.id if isinstance(b, ast.Name) else getattr(b, "attr", "") for b in cls.bases}
    if not ({"dataclass"} & _decorator_names(cls) or "NamedTuple" in bases):
        return None
    out = []
    for stmt in cls.body:
        if not (isinstance(stmt, ast.AnnAssign) and isinstance(stmt.target, ast.Name)):
            continue
        if "ClassVar" in ast.unparse(stmt.annotation):
            continue
        v = stmt.value
        if (isinstance(v, ast.Call) and getattr(v.func, "id", getattr(v.func, "attr", "")) == "field"
                and any(k.arg == "init" and isinstance(k.value, ast.Constant) and k.value.value is False
                        for k in v.keywords)):
            continue
        out.append(stmt.target.id)
    return out


def _missing_parameters(doc: str, names) -> list[str]:
    return [n for n in names if not re.search(rf"(?<![\w.]){re.escape(n)}(?!\w)", doc)]


def check_source(source: str, module: str) -> list[str]:
    """Problems of one module's source, each as ``module:line name: what is missing``."""
    tree = ast.parse(source)
    problems: list[str] = []
    kernels = module.rsplit(".", 1)[-1] == "kernels"

    def report(node, name, what):
        problems.append(f"{module}:{node.lineno} {name}: {what}")

    def check_function(fn, name, public):
        doc = ast.get_docstring(fn)
        if kernels and not (doc and (_EQUATION.search(doc) or _SERVES.search(doc))):
            report(fn, name, "a kernel that names no equation (Eq. N) and no kernel it serves")
        if not public:
            return
        if not doc:
            report(fn, name, "no docstring")
            return
        missing = _missing_parameters(doc, _parameters(fn))
        if missing:
            report(fn, name, "parameters not described: " + ", ".join(missing))
        if _returns_value(fn) and not _is_property(fn) and not _RETURNS.search(doc):
            report(fn, name, "returns a value but the docstring does not say what (no 'Returns')")

    def check_class(cls, name, public):
        doc = ast.get_docstring(cls)
        init = next((s for s in cls.body if isinstance(s, (ast.FunctionDef, ast.AsyncFunctionDef))
                     and s.name == "__init__"), None)
        if public:
            if not doc:
                report(cls, name, "no docstring")
            params = _parameters(init) if init is not None else (_class_fields(cls) or [])
            text = (doc or "") + "\n" + ((ast.get_docstring(init) or "") if init is not None else "")
            missing = _missing_parameters(text, params)
            if doc and missing:
                report(cls, name, "parameters not described: " + ", ".join(missing))
        for stmt in cls.body:
            if isinstance(stmt, (ast.FunctionDef, ast.AsyncFunctionDef)):
                check_function(stmt, f"{name}.{stmt.name}", public and not stmt.name.startswith("_"))
            elif isinstance(stmt, ast.ClassDef):
                check_class(stmt, f"{name}.{stmt.name}", public and not stmt.name.startswith("_"))

    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            doc = ast.get_docstring(node) or ""
            if "THEORY.md" in doc:
                where = getattr(node, "name", "(module)")
                problems.append(f"{module}:{getattr(node, 'lineno', 1)} {where}: points to THEORY.md, which is "
                                "not in the repository (docs/theory.md or the paper's equation number)")
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            check_function(node, node.name, not node.name.startswith("_"))
        elif isinstance(node, ast.ClassDef):
            check_class(node, node.name, not node.name.startswith("_"))
    return problems


def package_problems(not_yet_covered=NOT_YET_COVERED) -> list[str]:
    """Problems of every module of the package not on ``not_yet_covered``."""
    problems = []
    for path in sorted(PACKAGE.rglob("*.py")):
        module = _module_name(path)
        if is_covered(module, not_yet_covered):
            problems += check_source(path.read_text(encoding="utf-8"), module)
    return problems


def test_every_covered_module_documents_its_public_api():
    problems = package_problems()
    assert not problems, f"{len(problems)} docstring problems:\n" + "\n".join(problems)


# The checker itself, on synthetic sources: it must fail where it should.

BAD = '''
"""Module. See THEORY.md."""
from dataclasses import dataclass, field

def undocumented(x):
    return x

def thrust(radius, rotor_speed, *args, **kwargs):
    """Thrust of a rotor of tip radius ``radius`` [m]."""
    return 2.0 * radius

def nothing(a):
    """Does something with a."""
    return None

@dataclass(frozen=True)
class Disk:
    """A disk of radius [m]."""
    radius: float
    area: float = field(init=False)
    n: int = 2

class Plain:
    """A plain class."""
    def __init__(self, speed):
        self.speed = speed

    @property
    def value(self):
        """The speed [m/s]."""
        return self.speed

    def twice(self, factor):
        """Twice."""
        return factor * self.speed

    def _private(self, y):
        return y

class _Hidden:
    def visible(self, z):
        return z
'''

GOOD = '''
"""Module; docs/theory.md has the theory."""
from dataclasses import dataclass

def thrust(radius, rotor_speed, *args, **kwargs):
    """Thrust of a rotor.

    Parameters
    ----------
    radius : float
        Tip radius R [m].
    rotor_speed : float
        Rotor speed Omega [rad/s].

    Returns
    -------
    float
        Thrust T [N].
    """
    return 2.0 * radius * rotor_speed

@dataclass
class Disk:
    """A disk.

    Parameters
    ----------
    radius : float
        Radius [m].
    """
    radius: float

class Plain:
    """A plain class."""
    def __init__(self, speed):
        """speed : float, the speed [m/s]."""

    def twice(self):
        """Return twice the speed [m/s]."""
        return 2 * self.speed
'''


def test_checker_finds_each_kind_of_problem():
    got = check_source(BAD, "pkg.bad")
    expected = [
        "pkg.bad:1 (module): points to THEORY.md",
        "pkg.bad:5 undocumented: no docstring",
        "pkg.bad:8 thrust: parameters not described: rotor_speed",
        "pkg.bad:8 thrust: returns a value but the docstring does not say what",
        "pkg.bad:17 Disk: parameters not described: n",
        "pkg.bad:23 Plain: parameters not described: speed",
        "pkg.bad:33 Plain.twice: parameters not described: factor",
        "pkg.bad:33 Plain.twice: returns a value but the docstring does not say what",
    ]
    for e in expected:
        assert any(p.startswith(e) for p in got), (e, got)
    assert len(got) == len(expected), got  # nothing for `nothing` (returns None), the property, private names


def test_checker_passes_a_documented_module():
    assert check_source(GOOD, "pkg.good") == []


def test_kernel_functions_name_an_equation():
    src = ('def _a(x):\n    """Induced inflow, Eq. 12."""\n    return x\n'
           'def _b(x):\n    """Helper of ``_a``."""\n    return x\n'
           'def _c(x):\n    """Something."""\n    return x\n')
    got = check_source(src, "pkg.kernels")
    assert len(got) == 1 and got[0].startswith("pkg.kernels:7 _c: a kernel that names no equation"), got
    assert check_source(src, "pkg.other") == []  # the rule is for kernels.py only


def test_not_yet_covered_by_name_and_prefix():
    listed = ("pkg.old", "pkg.new.")
    assert not is_covered("pkg.old", listed) and is_covered("pkg.old.sub", listed)
    assert not is_covered("pkg.new.part", listed) and is_covered("pkg.newer", listed)
    assert is_covered("pkg.brand_new", listed)  # a module nobody listed must pass
