"""MkDocs hooks of the documentation site (``mkdocs build --strict``).

* generated pages, from the code (never typed twice): ``equations.md`` (every equation of the paper
  with the functions whose docstrings cite it, by scanning the package's source), ``case_files.md``
  (the annotated case-file template and the accepted keys of every table, from
  :mod:`coaxrotor.io.case`), ``api.md`` (mkdocstrings reference of the public modules) and
  ``validation.md`` (the Harrington comparison run at build time);
* executed examples: a fenced block whose info string is ``python exec`` is run (one namespace per
  page, in order) and its printed output shown under it; an exception fails the build.
"""

from __future__ import annotations

import ast
import contextlib
import io
import re
import sys
from pathlib import Path

from mkdocs.exceptions import PluginError
from mkdocs.structure.files import File

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src"
if str(SRC) not in sys.path:
    sys.path.insert(0, str(SRC))

N_EQUATIONS = 37  # numbered equations of Leishman & Ananthan (2006)
EQ = re.compile(r"Eqs?\.\s*(\d+)(?:\s*[-\u2013]\s*(\d+))?((?:\s*(?:,|and)\s*\d+)*)")
API_MODULES = (
    "coaxrotor.geometry", "coaxrotor.operating", "coaxrotor.momentum", "coaxrotor.bemt.solver",
    "coaxrotor.bemt.kernels", "coaxrotor.bemt.presets", "coaxrotor.bemt.interference", "coaxrotor.controls",
    "coaxrotor.trim", "coaxrotor.results", "coaxrotor.metrics", "coaxrotor.analysis", "coaxrotor.sweeps",
    "coaxrotor.sweep.spec", "coaxrotor.sweep.engine", "coaxrotor.sweep.runner", "coaxrotor.airfoils.formats",
    "coaxrotor.design.ideal", "coaxrotor.design.optimize", "coaxrotor.fvm.solver", "coaxrotor.fvm.settings",
    "coaxrotor.fvm.convergence", "coaxrotor.io.case", "coaxrotor.io.stand", "coaxrotor.io.measurements",
    "coaxrotor.io.propeller_data", "coaxrotor.io.design_case", "coaxrotor.cases.harrington", "coaxrotor.cases.mtr",
    "coaxrotor.cases.propellers",
)
STATS = {"executed_blocks": 0}


def _equation_index() -> dict[int, list[str]]:
    """{equation number: [qualified names whose docstrings cite it]} over src/coaxrotor."""
    index: dict[int, list[str]] = {}
    for path in sorted((SRC / "coaxrotor").rglob("*.py")):
        mod = ".".join(path.relative_to(SRC).with_suffix("").parts).removesuffix(".__init__")
        tree = ast.parse(path.read_text(encoding="utf-8"))
        nodes = [(mod, tree)]

        def visit(node, prefix):
            for child in ast.iter_child_nodes(node):
                if isinstance(child, (ast.FunctionDef, ast.ClassDef)):
                    nodes.append((f"{prefix}.{child.name}", child))
                    visit(child, f"{prefix}.{child.name}")

        visit(tree, mod)
        for name, node in nodes:
            doc = ast.get_docstring(node) or ""
            for m in EQ.finditer(doc):
                a = int(m.group(1))
                b = int(m.group(2)) if m.group(2) else a
                extra = [int(x) for x in re.findall(r"\d+", m.group(3) or "")]
                for k in list(range(a, b + 1)) + extra:
                    if 1 <= k <= N_EQUATIONS and name not in index.setdefault(k, []):
                        index[k].append(name)
    return index


def _equations_page() -> str:
    idx = _equation_index()
    lines = ["# Equations of the paper in the code", "",
             "Every numbered equation of Leishman & Ananthan (2006) with the functions, classes and modules "
             "whose docstrings cite it (generated from the source at build time; the links go to the API "
             "reference).", "", "| equation | implemented in |", "|---|---|"]
    missing = []
    for k in range(1, N_EQUATIONS + 1):
        names = idx.get(k, [])
        if not names:
            missing.append(k)
        shown = ", ".join(_api_link(n) for n in names[:8]) + (f" and {len(names) - 8} more" if len(names) > 8 else "")
        lines.append(f"| Eq. {k} | {shown or '(cited by no docstring)'} |")
    lines += ["", f"{N_EQUATIONS - len(missing)} of {N_EQUATIONS} equations are cited by the code."]
    if missing:
        lines.append("Not cited by any docstring: " + ", ".join(f"Eq. {k}" for k in missing) + ".")
    return "\n".join(lines) + "\n"


def _api_link(name: str) -> str:
    mod = next((m for m in sorted(API_MODULES, key=len, reverse=True) if name == m or name.startswith(m + ".")), None)
    short = name.removeprefix("coaxrotor.")
    if mod is None or any(part.startswith("_") for part in name.split(".")):
        return f"`{short}`"
    return f"[`{short}`](api.md#{name})"


def _case_files_page() -> str:
    from coaxrotor.io import case as C

    lines = ["# Case files", "",
             "A case file is TOML. `coaxrotor init case.toml` writes this annotated template (every key with "
             "its unit and default); the tables below list the keys each table accepts. Both are generated "
             "from `coaxrotor.io.case` at build time.", "", "```toml", C.TEMPLATE.rstrip(), "```", "",
             "| table | accepted keys |", "|---|---|"]
    tables = [("top level", "TOP_KEYS"), ("[blade]", "BLADE_KEYS"), ("[upper], [lower], [single]", "ROTOR_KEYS"),
              ("[operating]", "OPERATING_KEYS"), ("[blade.section]", "SECTION_KEYS")]
    for label, attr in tables:
        keys = getattr(C, attr, None)
        if isinstance(keys, dict):
            keys = sorted({k for v in keys.values() for k in (v if isinstance(v, (set, frozenset, list, tuple)) else [v])}
                          | set(keys))
        if keys:
            lines.append(f"| {label} | " + ", ".join(f"`{k}`" for k in sorted(keys)) + " |")
    from dataclasses import fields

    from coaxrotor.bemt import BEMTSettings

    lines.append("| [solver] | `preset`, " + ", ".join(f"`{f.name}`" for f in fields(BEMTSettings)) + " |")
    from coaxrotor.bemt.presets import describe_presets

    lines += ["", "## Physics presets (`[solver] preset`)", "", "```", describe_presets().rstrip(), "```"]
    return "\n".join(lines) + "\n"


def _api_page() -> str:
    lines = ["# API reference", "", "Generated from the docstrings (mkdocstrings).", ""]
    for m in API_MODULES:
        lines += [f"::: {m}", "    options:", "      heading_level: 2", ""]
    return "\n".join(lines)


def _validation_page() -> str:
    from coaxrotor.analysis import compare_with_measurements
    from coaxrotor.cases import harrington as H

    lines = ["# Validation: Harrington (NACA TN 2318)", "",
             "Computed at build time with the paper's BEMT settings (small-angle form, Prandtl tip loss, "
             "one-way coupling): each measured point whose marker the digitizer could identify "
             "(`harrington.usable_measurements`) trimmed as it was flown (torque balance for the coaxial), "
             "CP compared. The best-physics rows, the free wake and the propeller validation are in the "
             "README and the pages of each model (`coaxrotor reproduce` writes them all).", "",
             "| rotor | data set | points | RMS CP error | largest |", "|---|---|---|---|---|"]
    for n in (1, 2):
        cmp = compare_with_measurements(H.harrington_rotor(n, "paper"), H.usable_measurements(n),
                                        H.bemt_settings("paper"))
        for s in cmp.summary:
            lines.append(f"| {n} | {s.rotors_running} at {s.tip_speed_ft_s:g} ft/s | {s.n} | {100 * s.rms_error:.2f}% | "
                         f"{100 * s.max_abs_error:.2f}% |")
    return "\n".join(lines) + "\n"


GENERATED = {"equations.md": _equations_page, "case_files.md": _case_files_page, "api.md": _api_page,
             "validation.md": _validation_page}


def on_files(files, config):
    for name, make in GENERATED.items():
        try:
            content = make()
        except Exception as exc:  # noqa: BLE001 - a broken generator must fail the build, with its reason
            raise PluginError(f"generating {name}: {type(exc).__name__}: {exc}") from exc
        files.append(File.generated(config, name, content=content))
    return files


_BLOCK = re.compile(r"^```python exec\n(.*?)^```\n", re.MULTILINE | re.DOTALL)


def on_page_markdown(markdown, page, config, files):
    if "```python exec" not in markdown:
        return markdown
    namespace: dict = {"__name__": f"docs_{page.file.src_uri}"}

    def run(m):
        code = m.group(1)
        buf = io.StringIO()
        try:
            with contextlib.redirect_stdout(buf):
                exec(compile(code, f"{page.file.src_uri} example", "exec"), namespace)  # noqa: S102
        except Exception as exc:  # noqa: BLE001 - a broken example fails the build
            raise PluginError(f"{page.file.src_uri}: example failed: {type(exc).__name__}: {exc}") from exc
        STATS["executed_blocks"] += 1
        out = buf.getvalue().rstrip()
        shown = f"```python\n{code}```\n"
        return shown + (f"\nOutput:\n\n```text\n{out}\n```\n" if out else "")

    return _BLOCK.sub(run, markdown)


# Sphinx-style cross-reference roles in the docstrings (:func:`x`, :class:`~a.b.C`): rendered by
# mkdocstrings as the role's name before the code span; shown as the code span alone, the last part of a
# "~"-prefixed name as Sphinx shows it
_ROLE = re.compile(r":(?:func|class|mod|meth|data|attr|obj|exc|const):(<code>)~?((?:[\w]+\.)*)([\w]+</code>)")


def _role(m):
    tilde = m.group(0).split(":", 2)[2].startswith("<code>~")
    return m.group(1) + ("" if tilde else m.group(2)) + m.group(3)


def on_page_content(html, page, config, files):
    return _ROLE.sub(_role, html)


def on_post_build(config):
    (Path(config["site_dir"]) / "executed_examples.txt").write_text(f"{STATS['executed_blocks']}\n")
