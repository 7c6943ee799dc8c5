# SPDX-License-Identifier: MIT
"""A run of any scene by the dda command line: the same state hash as the bindings' World
stepping the same scene file, and its frames exported for ParaView (dda.scene_vtk) read back by
meshio with every array the format promises."""
from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import dda
from dda import scene_vtk

REPO = Path(__file__).resolve().parents[2]


def _cli() -> Path:
    exe = Path(os.environ.get("DDA_CPP_BUILD_DIR", REPO / "build")) / "cli" / "dda"
    if not exe.is_file():
        pytest.skip("cli/dda not built (cmake --build build)")
    return exe


@pytest.fixture(scope="module")
def granular_run(tmp_path_factory):
    """100 grains falling into a box, 40 steps, a frame every 20."""
    work = tmp_path_factory.mktemp("scene_run")
    exe = _cli()
    subprocess.run([exe, "scene", "granular_box", "--out", work / "box.json"], check=True, capture_output=True)
    subprocess.run([exe, "run", work / "box.json", "--out", work / "run", "--steps", "40", "--frame-every", "20", "-q"],
                   check=True, capture_output=True)
    return work


def test_the_command_line_and_the_bindings_give_the_same_state(granular_run):
    world = dda.World(dda.load_scene(str(granular_run / "box.json")))
    dda.run(world, 40)
    summary = json.loads((granular_run / "run" / "summary.json").read_text())
    assert f"{world.state_hash():016x}" == summary["state_hash"]
    assert summary["steps"] == 40 and summary["blocks"] == world.block_count


def test_the_history_names_a_step_as_its_step_report_does(granular_run):
    world = dda.World(dda.load_scene(str(granular_run / "box.json")))
    reports = []
    dda.run(world, 40, progress=False, callback=lambda w, r: reports.append(r))
    history = dda.load_run(granular_run / "run").history
    per_step = [c for c in history if not c.startswith("block") and c != "kinetic_energy_J_per_m"]
    assert per_step and all(hasattr(reports[-1], c) for c in per_step), per_step
    for c in ("time_s", "dt_s", "contacts", "max_penetration_m", "penalty"):
        np.testing.assert_allclose(history[c], [getattr(r, c) for r in reports], rtol=1e-8)
    np.testing.assert_array_equal(history["step"], [r.step + 1 for r in reports])  # steps completed


def test_the_frames_export_to_vtu_with_every_array(granular_run):
    run = granular_run / "run"
    written = scene_vtk.export_scene_run(run)
    meshio = pytest.importorskip("meshio")
    assert [p.name for p in written["pvd"]] == ["blocks.pvd", "fixed.pvd", "contacts.pvd"]
    assert len(written["blocks"]) == 3  # steps 0, 20, 40
    frame = json.loads((run / "frames" / "frame_000040.json").read_text())
    model = np.asarray(frame["blocks"]["model"])
    blocks = meshio.read(written["blocks"][-1])
    moving = int(np.sum(model != scene_vtk.FIXED_MODEL))
    assert sum(len(c.data) for c in blocks.cells) == moving
    stress = np.concatenate(blocks.cell_data["stress"])
    assert stress.shape == (moving, 9)
    stress = stress.reshape(-1, 3, 3)
    assert stress.shape == (moving, 3, 3) and np.allclose(stress, stress.transpose(0, 2, 1))
    ids = np.concatenate(blocks.cell_data["block"])
    s = np.asarray(frame["blocks"]["stress"]).reshape(-1, 3)
    assert np.array_equal(stress[:, 0, 0], s[ids, 0]) and np.array_equal(stress[:, 0, 1], s[ids, 2])
    v = np.concatenate(blocks.cell_data["velocity"])
    assert v.shape == (moving, 3) and np.array_equal(v[:, :2], np.asarray(frame["blocks"]["velocity"]).reshape(-1, 2)[ids])
    assert np.abs(v[:, :2]).max() > 0  # the grains are falling
    fixed = meshio.read(written["fixed"][-1])
    assert sum(len(c.data) for c in fixed.cells) == len(model) - moving
    contacts = meshio.read(written["contacts"][-1])
    n = len(frame["contacts"]["a"])
    force = contacts.cell_data["force"][0]
    assert force.shape == (n, 3) and n > 0
    normal = np.asarray(frame["contacts"]["normal"]).reshape(-1, 2)
    fn = np.asarray(frame["contacts"]["normal_force"])
    assert np.allclose(np.einsum("ij,ij->i", force[:, :2], normal), fn)  # the normal part is the normal force
    pvd = (run / "vtk" / "blocks.pvd").read_text()
    assert pvd.count("<DataSet") == 3 and 'file="blocks_000040.vtu"' in pvd


def test_a_biaxial_run_folder_is_refused_by_name(tmp_path):
    (tmp_path / "frames").mkdir()
    (tmp_path / "frames" / "frame_000000.json").write_text(json.dumps({"step": 0, "particles": {}}))
    (tmp_path / "scene.json").write_text(json.dumps({"blocks": []}))
    with pytest.raises(ValueError, match="not a frame of dda run"):
        scene_vtk.export_scene_run(tmp_path)
    assert scene_vtk.main([str(tmp_path / "missing")]) == 2


def test_python_m_dda_runs_the_same_command_line_bit_for_bit(granular_run, tmp_path):
    """python -m dda run is the dda executable's code: the same scene gives the same summary hash
    and the same history, and the same refusals."""
    import sys

    env = dict(os.environ)
    r = subprocess.run([sys.executable, "-m", "dda", "run", str(granular_run / "box.json"), "--out", str(tmp_path / "py"),
                        "--steps", "40", "--frame-every", "20", "-q"], capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stderr
    ours = json.loads((tmp_path / "py" / "summary.json").read_text())
    theirs = json.loads((granular_run / "run" / "summary.json").read_text())
    assert ours["state_hash"] == theirs["state_hash"]
    cut = lambda path: [line.split(",")[:15] for line in path.read_text().splitlines()]  # noqa: E731
    assert cut(tmp_path / "py" / "history.csv") == cut(granular_run / "run" / "history.csv")
    usage = subprocess.run([sys.executable, "-m", "dda", "--help"], capture_output=True, text=True, timeout=60)
    assert usage.returncode == 0 and "usage: python -m dda SUBCOMMAND" in usage.stdout and "scene" in usage.stdout
    bad = subprocess.run([sys.executable, "-m", "dda", "run", "missing.json", "--out", str(tmp_path / "x"), "--steps", "5"],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "cannot open scene file missing.json" in bad.stderr


def test_python_m_dda_biaxial_is_dda_biaxial_and_its_members_relaunch_python(tmp_path):
    """python -m dda biaxial is the dda executable's biaxial test: the same options give the same
    state hash, and an ensemble's members (started as python -m dda biaxial again) give the single
    runs' hashes of their seeds."""
    import sys

    (tmp_path / "short.json").write_text('{"segments": [{"load_to_strain": 0.002}]}')
    small = ["--rows", "3", "--long-row", "4", "--protocol", str(tmp_path / "short.json"), "--strain-per-step", "2e-4",
             "--frame-every", "0", "--perturbation", "1e-7", "-q"]
    hash_of = lambda run: json.loads((run / "summary.json").read_text())["state_hash"]  # noqa: E731
    subprocess.run([_cli(), "biaxial", "--out", tmp_path / "exe", "--perturbation-seed", "2", *small], check=True,
                   capture_output=True, timeout=300)
    r = subprocess.run([sys.executable, "-m", "dda", "biaxial", "--out", str(tmp_path / "py"), "--perturbation-seed", "2",
                        *small], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert hash_of(tmp_path / "py") == hash_of(tmp_path / "exe")
    r = subprocess.run([sys.executable, "-m", "dda", "biaxial", "--out", str(tmp_path / "ens"), "--ensemble", "2",
                        "--jobs", "2", "--perturbation-seed", "1", *small], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and "ensemble of 2 members (0 failed)" in r.stdout, r.stderr
    assert hash_of(tmp_path / "ens" / "members" / "member_001") == hash_of(tmp_path / "exe")
    help_text = subprocess.run([sys.executable, "-m", "dda", "biaxial", "--help"], capture_output=True, text=True,
                               timeout=60).stdout
    for option in ("--random", "--seed", "--target-porosity", "--checkpoint-every", "--resume", "--time-step"):
        assert option in help_text, option


def test_any_scene_is_analysed_live_and_from_its_run_folder_alike(granular_run, tmp_path):
    """snapshot_from_world of a plain World and dda analyze of its run folder read the same
    particles and walls: the Voronoi porosity over the particles' convex hull, the coordination
    and the rotations agree with frames.csv at step 40."""
    import csv

    from dda import analysis as an

    world = dda.World(dda.load_scene(str(granular_run / "box.json")))
    dda.run(world, 40)
    s = an.snapshot_from_world(world)
    fixed = [i for i, m in enumerate(world.block_models) if m == dda.BlockModel.Fixed]
    assert s.wall_count == len(fixed) == 3 and s.particle_count == world.block_count - 3
    assert set(s.contacts["b"][s.contacts["b"] < 0]) <= {-1, -2, -3}
    hull = an.convex_hull_domain(s)
    vp = an.voronoi_porosity(s, an.VoronoiOptions(domain=hull))
    assert vp.cell_area_sum == pytest.approx(vp.box_area, rel=1e-12)
    r = subprocess.run([_cli(), "analyze", granular_run / "run", "--out", tmp_path / "ana"], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    row = {int(x["step"]): x for x in csv.DictReader(open(tmp_path / "ana" / "frames.csv"))}[40]
    assert float(row["voronoi_porosity"]) == pytest.approx(vp.global_porosity, rel=1e-8)
    assert float(row["hull_area_m2"]) == pytest.approx(vp.box_area, rel=1e-8)
    assert float(row["coordination"]) == pytest.approx(an.coordination(s).z, rel=1e-8)
    assert int(row["walls"]) == 3
    # load_run reads the same snapshot from the run folder's last frame.
    run = dda.load_run(granular_run / "run")
    saved = run.frame(-1)
    assert not saved.biaxial and saved.step == 40 and list(saved.wall_blocks) == fixed
    f = run.snapshot(-1)
    np.testing.assert_array_equal(f.xy, s.xy)
    np.testing.assert_array_equal(f.vertex_begin, s.vertex_begin)
    assert f.box == s.box and f.wall_count == s.wall_count
    for k in s.contacts:
        np.testing.assert_array_equal(f.contacts[k], s.contacts[k])
    with pytest.raises(TypeError, match="expected a BiaxialTest or a World"):
        an.snapshot_from_world("not a world")


def test_dda_run_vtk_writes_the_export_and_vtk_reads_it(granular_run, tmp_path):
    """dda run --vtk writes, as the run goes, the files python -m dda.scene_vtk exports from the
    finished run (one code: the same bytes), and VTK's own XML reader reads every array."""
    r = subprocess.run([_cli(), "run", granular_run / "box.json", "--out", tmp_path / "run", "--steps", "40",
                        "--frame-every", "20", "--vtk", "-q"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    live = tmp_path / "run" / "vtk"
    exported = scene_vtk.export_scene_run(tmp_path / "run", tmp_path / "exported")
    names = sorted(p.name for p in live.iterdir())
    assert names == sorted(p.name for p in (tmp_path / "exported").iterdir()) and len(names) == 12
    for name in names:
        assert (live / name).read_bytes() == (tmp_path / "exported" / name).read_bytes(), name
    assert exported["pvd"][0].read_text().count("<DataSet") == 3
    xml = pytest.importorskip("vtkmodules.vtkIOXML")
    from vtkmodules.util.numpy_support import vtk_to_numpy

    frame = json.loads((tmp_path / "run" / "frames" / "frame_000040.json").read_text())
    model = np.asarray(frame["blocks"]["model"])
    reader = xml.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(live / "blocks_000040.vtu"))
    reader.Update()
    grid = reader.GetOutput()
    assert reader.GetErrorCode() == 0 and grid.GetNumberOfCells() == int(np.sum(model != scene_vtk.FIXED_MODEL))
    cells = grid.GetCellData()
    ids = vtk_to_numpy(cells.GetArray("block"))
    stress = vtk_to_numpy(cells.GetArray("stress")).reshape(-1, 3, 3)
    s = np.asarray(frame["blocks"]["stress"]).reshape(-1, 3)
    assert np.array_equal(stress[:, 1, 1], s[ids, 1]) and np.array_equal(stress[:, 1, 0], s[ids, 2])
    for name, comps in (("velocity", 3), ("angular_velocity_rad_s", 1), ("rotation_rad", 1), ("mean_stress", 1), ("model", 1),
                        ("material", 1)):
        assert cells.GetArray(name).GetNumberOfComponents() == comps, name
    reader.SetFileName(str(live / "contacts_000040.vtu"))
    reader.Update()
    contacts = reader.GetOutput()
    assert contacts.GetNumberOfCells() == len(frame["contacts"]["a"]) > 0
    force = vtk_to_numpy(contacts.GetCellData().GetArray("force"))
    assert force.shape == (len(frame["contacts"]["a"]), 3)


def test_a_scene_built_in_python_carries_its_schedule_and_run_to_dda_run(tmp_path):
    """A Python scene with a ramped load (TimeTable) and a RunRequest, saved and run by
    `dda run FILE --out RUN` with no other argument: the run follows the request and ends at
    the state the bindings' World reaches; the ramp is in force (the block lags the constant load)."""
    scene = dda.Scene()
    b = dda.BlockSpec([(0, 0), (1, 0), (1, 1), (0, 1)], model=dda.BlockModel.Rigid)
    scene.add_block(b)
    scene.settings.mode = dda.AnalysisMode.Dynamic
    scene.settings.time_step = scene.settings.max_time_step = 1e-2
    scene.settings.adapt_time_step = False
    scene.point_loads = [dda.PointLoad(0, (0.5, 0.5), (2650.0, 0.0), schedule=dda.TimeTable([0, 1], [0, 1]))]
    scene.run = dda.RunRequest(steps=100, frame_every=50)
    path = tmp_path / "ramp.json"
    dda.save_scene(scene, str(path))
    r = subprocess.run([_cli(), "run", path, "--out", tmp_path / "run", "-q"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in (tmp_path / "run" / "frames").iterdir()) == [
        "frame_000000.json", "frame_000050.json", "frame_000100.json"]
    world = dda.World(dda.load_scene(str(path)))
    dda.run(world, 100)
    assert f"{world.state_hash():016x}" == json.loads((tmp_path / "run" / "summary.json").read_text())["state_hash"]
    x = world.centroids[0][0] - 0.5
    assert x == pytest.approx(0.169175, rel=1e-9)  # Shi's scheme under F0 t / T at dt = T / 100 (time_table_test)
    steady = dda.load_scene(str(path))
    steady.point_loads = [dda.PointLoad(0, (0.5, 0.5), (2650.0, 0.0))]
    w2 = dda.World(steady)
    dda.run(w2, 100)
    assert w2.centroids[0][0] - 0.5 > 2.5 * x  # a constant load pushes the block three times as far by t = 1 s
