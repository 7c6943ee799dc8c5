# SPDX-License-Identifier: MIT
"""The example scenes (examples/scenes/): each scene file is what its script builds, each script
runs, draws and passes its physical check in a short version, and `dda run` of each scene file
writes a run folder whose ParaView files hold the arrays docs/user_guide/run_folder.md names."""
from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import dda

REPO = Path(__file__).resolve().parents[1].parent
SCENES = REPO / "examples" / "scenes"
EXAMPLES = {"incline": ["--steps", "300"], "arch": ["--steps", "150"], "slope": ["--steps", "300"],
            "silo": ["--steps", "2500"]}


def _module(name: str):
    if str(SCENES) not in sys.path:
        sys.path.insert(0, str(SCENES))  # the scripts' shared _example.py, as when they run as scripts
    spec = importlib.util.spec_from_file_location(f"example_{name}", SCENES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_the_scene_file_is_what_its_script_builds(name):
    built = dda.scene_to_json(_module(name).build_scene())
    assert dda.scene_to_json(dda.load_scene(str(SCENES / f"{name}.json"))) == built, \
        f"examples/scenes/{name}.json is stale: python3 examples/scenes/{name}.py --write"


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_the_example_runs_draws_and_passes_its_check(name, tmp_path):
    r = subprocess.run([sys.executable, str(SCENES / f"{name}.py"), "--out", str(tmp_path), *EXAMPLES[name]],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    figures = list(tmp_path.glob("*.png"))
    assert figures and figures[0].stat().st_size > 10_000
    measured = json.loads(r.stdout.strip().splitlines()[-1])
    if name == "incline":
        assert abs(measured["relative_error"]) < 1e-4
    if name == "slope":
        assert measured["toe_55"]["predicted_m"] == 0 and max(measured["toe_55"]["displacement_m"]) < 1e-4
        assert abs(measured["toe_40"]["relative_error"]) < 1e-3
    if name == "arch":
        assert measured["thick_late_settlement_m"] == pytest.approx(0, abs=1e-9)
        assert measured["thin_late_settlement_m"] > 1e-5
    if name == "silo":
        assert measured["samples"] > 0
        assert abs(measured["floor_share"] - measured["janssen_floor_share"]) < 0.05
    print(name, measured)


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_dda_run_of_the_scene_file_writes_frames_paraview_reads(name, tmp_path):
    exe = REPO / "build" / "cli" / "dda"
    if not exe.is_file():
        pytest.skip("cli/dda not built")
    meshio = pytest.importorskip("meshio")
    run = tmp_path / "run"
    r = subprocess.run([exe, "run", SCENES / f"{name}.json", "--out", run, "--steps", "20", "--frame-every", "10",
                        "--vtk", "-q"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert (run / "history.csv").is_file() and (run / "summary.json").is_file()
    frame = json.loads((run / "frames" / "frame_000020.json").read_text())
    model = np.asarray(frame["blocks"]["model"])
    free = int(np.sum((model != 2) & (np.asarray(frame["blocks"]["prescribed"]) == 0)))  # as the VTK files split them
    blocks = meshio.read(run / "vtk" / "blocks_000020.vtu")
    assert sum(len(c.data) for c in blocks.cells) == free
    for key, width in (("velocity", 3), ("stress", 9), ("rotation_rad", None), ("mean_stress", None), ("block", None),
                       ("model", None), ("material", None), ("angular_velocity_rad_s", None)):
        v = np.concatenate(blocks.cell_data[key])
        assert v.shape == ((free, width) if width else (free,)), key
    fixed = meshio.read(run / "vtk" / "fixed_000020.vtu")
    assert sum(len(c.data) for c in fixed.cells) == len(model) - free
    contacts = meshio.read(run / "vtk" / "contacts_000020.vtu")
    assert contacts.cell_data["force"][0].shape == (len(frame["contacts"]["a"]), 3)
    assert (run / "vtk" / "blocks.pvd").read_text().count("<DataSet") == 3
