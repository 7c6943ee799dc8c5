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
              "random_specimen": "`random_specimen` (RandomSpecimenSpec: the biaxial test's random specimens)"}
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
    out = DOCS / "user_guide" / "settings.md"
    out.parent.mkdir(exist_ok=True)
    text = "\n".join(lines)
    if not out.exists() or out.read_text() != text:
        out.write_text(text)


_settings_page()
