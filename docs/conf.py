# SPDX-License-Identifier: MIT
"""Sphinx configuration of the libdda documentation (built by scripts/docs.sh, warnings as errors)."""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
BUILD = ROOT / os.environ.get("DDA_DOCS_BUILD", "build/docs")  # a relative path is the root's

project = "libdda"
author = "the libdda developers"
copyright = "2026, the libdda developers (MIT licence)"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "breathe",
    "sphinx_gallery.gen_gallery",
]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["results/data/**", "tutorials/README.md", "tutorials/*.py", "sg_execution_times.rst"]
myst_heading_anchors = 4
myst_enable_extensions = ["dollarmath"]
html_theme = "alabaster"
html_static_path: list[str] = []
html_title = "libdda"

# The tutorials run when the documentation builds (sphinx-gallery), so they cannot rot.
sphinx_gallery_conf = {
    "examples_dirs": "tutorials",
    "gallery_dirs": "auto_tutorials",
    "filename_pattern": r"/tutorial_",
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
}

# Python API from the docstrings of the installed package (pip install . builds it).
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "undoc-members": True}

# C++ API: Doxygen's XML of the public headers, read by Breathe.
doxygen_xml = BUILD / "doxygen" / "xml"
breathe_projects = {"libdda": str(doxygen_xml)}
breathe_default_project = "libdda"


def _run_doxygen(app) -> None:  # noqa: ANN001 (sphinx's Sphinx object)
    (BUILD / "doxygen").mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, DDA_DOXYGEN_OUT=str(BUILD / "doxygen"), DDA_ROOT=str(ROOT))
    subprocess.run(["doxygen", str(DOCS / "Doxyfile")], check=True, cwd=DOCS, env=env,
                   stdout=subprocess.DEVNULL)


def _plain_docstrings(app, what, name, obj, options, lines) -> None:  # noqa: ANN001, ARG001
    """The extension's docstrings (pybind11, dda._core) are plain text with units and formulas
    (|V_i|, **fields), not reStructuredText: they are shown as they are written."""
    module = getattr(obj, "__module__", "") or ""
    if (module.startswith("dda._core") or "pybind11" in type(obj).__name__ or type(obj).__name__ == "builtin_function_or_method"
            or type(obj).__name__ == "instancemethod" or type(obj).__name__ == "property" and module == "") and lines:
        lines[:] = ["::", ""] + ["   " + line for line in lines] + [""]


def setup(app) -> None:  # noqa: ANN001
    app.connect("builder-inited", _run_doxygen)
    app.connect("autodoc-process-docstring", _plain_docstrings)


def _settings_page() -> None:
    """docs/user_guide/settings.md from the one settings table (dda.SETTINGS), so that the
    page cannot drift from what the scene reader, the CLIs and the bindings validate."""
    import dda

    groups: dict[str, list[dict]] = {}
    for row in dda.SETTINGS:
        groups.setdefault(row["group"], []).append(row)
    titles = {"settings": "`settings` (Settings: the engine's numerical settings)",
              "diagnostics": "`settings.diagnostics` (SolverDiagnostics: switches for diagnosing and measuring the "
                             "solver; written only when one differs from its default)",
              "random_specimen": "`random_specimen` (RandomSpecimenSpec: the biaxial test's random specimens)",
              "layout": "`layout` (SpecimenLayout: the lattice specimen's sizes)",
              "biaxial": "`biaxial` (BiaxialConfig: the biaxial test's loads, plates and limits)"}
    lines = ["# Scene-file settings", "",
             "Every field a scene file's settings may hold, with its unit, its valid range and its default,",
             "generated from the settings table (`dda/settings_table.h`, `dda.SETTINGS`) that the scene reader,",
             "the command lines and the Python bindings validate against. A value outside its range is refused",
             "with the field's name.", ""]
    for group, rows in groups.items():
        lines += [f"## {titles.get(group, group)}", "", "| field | unit | valid range | default | meaning |",
                  "|---|---|---|---|---|"]
        for r in rows:
            doc = r["doc"].replace("|", "\\|")
            lines.append(f"| `{r['name']}` | {r['unit']} | {r['range']} | {r['default']} | {doc} |")
        lines.append("")
    _write_if_changed(DOCS / "user_guide" / "settings.md", "\n".join(lines))


def _write_if_changed(out: Path, text: str) -> None:
    out.parent.mkdir(exist_ok=True)
    if not out.exists() or out.read_text() != text:
        out.write_text(text)


# The command lines whose --help makes the CLI page: the C++ programs of the build's examples/
# and the package's python -m entry points, with what each is for.
CLI_PROGRAMS = [
    ("layout_study", "the consolidated packing of candidate specimen layouts"),
    ("bench_scaling", "benchmark: the step's cost and stage breakdown against the particle count"),
    ("speed_vs_error", "benchmark: error against wall time over grids of the solver's knobs"),
    ("incline_slide", "the sliding block against its analytic answer"),
]
PYTHON_PROGRAMS = [
    ("dda", "the dda command line from Python: the same subcommands and code as the dda executable"),
    ("dda.biaxial", "the biaxial test from Python; --from-run draws a run's figures and report"),
    ("dda.shear_zone", "the shear-band report of a run folder"),
    ("dda.scene_vtk", "ParaView files (.vtu, .pvd) of a run folder written by dda run"),
]


def _cli_page() -> None:
    """docs/user_guide/cli.md from each program's own --help, so the page is what the programs
    say. The C++ programs come from the build (DDA_BUILD_DIR, default build/), which scripts/docs.sh
    requires."""
    import sys

    build = ROOT / os.environ.get("DDA_BUILD_DIR", "build")
    examples = build / "examples"
    lines = ["# Command lines", "",
             "Generated from each program's `--help` when the documentation builds; do not edit by hand.",
             "A value outside its range is refused before any work, with a message naming the option or",
             "the setting it sets, and exit code 2 (`python -m dda.biaxial`: 1; see [errors](errors.md)).",
             "`dda` is built into `build/cli/`, the other C++ programs into `build/examples/`; the Python",
             "ones come with `pip install .`.", ""]
    dda = build / "cli" / "dda"
    if not dda.exists():
        raise RuntimeError(f"docs: {dda} is not built (cmake --build build, or bash scripts/test.sh)")
    lines += ["## `dda`", "", "Any scene file from the command line: `dda run` into a run folder "
              "([its formats](run_folder.md)), `dda scene` to write one of the library's scenes; `dda biaxial` "
              "is the paper's biaxial test, with its ensembles, random specimens and checkpoints "
              "(`build/examples/biaxial_sand` is the same program under its own name); `dda analyze` the "
              "micro-mechanics of any run folder (`build/examples/analyze_run`). `python -m dda` "
              "gives the same subcommands with the same options.", ""]
    for sub in (["--help"], ["run", "--help"], ["scene", "--help"], ["biaxial", "--help"], ["analyze", "--help"]):
        text = subprocess.run([str(dda), *sub], check=True, capture_output=True, text=True, timeout=60).stdout
        lines += [f"`dda {' '.join(sub)}`:", "", "```text", text.rstrip(), "```", ""]
    for name, what in CLI_PROGRAMS:
        exe = examples / name
        if not exe.exists():
            raise RuntimeError(f"docs: {exe} is not built (cmake --build build, or bash scripts/test.sh)")
        text = subprocess.run([str(exe), "--help"], check=True, capture_output=True, text=True, timeout=60).stdout
        lines += [f"## `{name}`", "", what[0].upper() + what[1:] + ".", "", "```text", text.rstrip(), "```", ""]
    for module, what in PYTHON_PROGRAMS:
        text = subprocess.run([sys.executable, "-m", module, "--help"], check=True, capture_output=True, text=True,
                              timeout=120, env=dict(os.environ, MPLBACKEND="Agg")).stdout
        lines += [f"## `python -m {module}`", "", what[0].upper() + what[1:] + ".", "", "```text", text.rstrip(), "```", ""]
    _write_if_changed(DOCS / "user_guide" / "cli.md", "\n".join(lines))


_settings_page()
_cli_page()
