# SPDX-License-Identifier: MIT
"""dda.analysis: every analysis function against a closed form, Snapshots from numpy arrays
(read-only views of their own memory), the helpers from a live test and a saved frame, the
stubs, and the exception paths of the bindings."""
from __future__ import annotations

import ast
import inspect
import json
import math
from pathlib import Path

import numpy as np
import pytest

import dda
import dda.analysis as an

PKG = Path(dda.__file__).resolve().parent


def ngon_area(n: int, r: float) -> float:
    return 0.5 * n * r * r * math.sin(2 * math.pi / n)


def square_lattice(rows: int, cols: int, a: float, r: float, sides: int, contacts: bool = True) -> an.Snapshot:
    """rows x cols regular n-gons of circumradius r on a square lattice of spacing a, the box
    [0, cols a] x [0, rows a]; with contacts, every lattice neighbour pair touches (closed, 1 N/m)."""
    centres = np.array([[(j + 0.5) * a, (i + 0.5) * a] for i in range(rows) for j in range(cols)])
    c = None
    if contacts:
        a_, b_, pt, nr = [], [], [], []
        for i in range(rows):
            for j in range(cols):
                k = i * cols + j
                for di, dj in ((0, 1), (1, 0)):
                    if i + di < rows and j + dj < cols:
                        m = (i + di) * cols + j + dj
                        a_.append(m)
                        b_.append(k)
                        pt.append(0.5 * (centres[k] + centres[m]))
                        d = centres[m] - centres[k]
                        nr.append(d / np.linalg.norm(d))
        m = len(a_)
        c = {"a": a_, "b": b_, "point": np.array(pt), "normal": np.array(nr), "normal_force": np.ones(m),
             "state": np.full(m, 2)}
    return an.regular_polygon_snapshot(centres, r, sides, box=(0, cols * a, 0, rows * a), contacts=c)


def triangular_lattice(rows: int, cols: int, d: float) -> an.Snapshot:
    """Circles' centres of a triangular lattice (spacing d, horizontal rows), 12-gons of radius d/2,
    every neighbour pair (distance d) in closed contact."""
    pts = np.array([[(j + 0.5 * (i % 2)) * d, i * d * math.sqrt(3) / 2] for i in range(rows) for j in range(cols)])
    a_, b_, pt, nr = [], [], [], []
    for k in range(len(pts)):
        for m in range(k + 1, len(pts)):
            dv = pts[m] - pts[k]
            if abs(np.linalg.norm(dv) - d) < 1e-9:
                a_.append(m)
                b_.append(k)
                pt.append(0.5 * (pts[k] + pts[m]))
                nr.append(dv / d)
    c = {"a": a_, "b": b_, "point": np.array(pt), "normal": np.array(nr), "normal_force": np.ones(len(a_)),
         "state": np.full(len(a_), 1)}
    return an.regular_polygon_snapshot(pts, 0.5 * d, 12, box=(-d, (cols + 1) * d, -d, rows * d), contacts=c)


# Snapshot ------------------------------------------------------------------------------------

def test_snapshot_from_arrays_and_views():
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    xy = np.vstack([sq, sq + [2, 0]])
    s = an.Snapshot(xy, [0, 4, 8], box=(-1, 4, -1, 2))
    assert s.particle_count == len(s) == 2 and s.contact_count == 0
    np.testing.assert_allclose(s.centroid, [[0.5, 0.5], [2.5, 0.5]])  # area centroids when not given
    np.testing.assert_array_equal(s.rotation_rad, [0, 0])
    assert s.box == (-1, 4, -1, 2)
    for arr in (s.xy, s.vertex_begin, s.centroid, s.rotation_rad, s.contacts["a"], s.particle_vertices(1)):
        assert not arr.flags.owndata and not arr.flags.writeable and arr.base is s
    np.testing.assert_array_equal(s.particle_vertices(1), sq + [2, 0])
    assert an.Snapshot(xy, [0, 4, 8]).box == (0, 3, 0, 1)  # default: the vertices' bounding box
    np.testing.assert_allclose(an.particle_areas(s), [1, 1])
    assert an.particle_area(s, 0) == pytest.approx(1.0)
    np.testing.assert_allclose(an.area_equivalent_radii(s), [1 / math.sqrt(math.pi)] * 2)


@pytest.mark.parametrize("kwargs, exc, match", [
    (dict(xy=np.zeros((4, 3)), vertex_begin=[0, 4]), ValueError, r"xy must be an \(N, 2\) array, got shape \(4, 3\)"),
    (dict(xy="abc", vertex_begin=[0, 4]), ValueError, r"xy must be an \(N, 2\) array"),
    (dict(vertex_begin=[]), ValueError, "vertex_begin must have #particles\\+1 entries"),
    (dict(vertex_begin=[0, 9]), ValueError, r"vertex_begin\[1\] = 9 is not a non-decreasing offset"),
    (dict(vertex_begin=[[0, 4]]), ValueError, "vertex_begin must be a 1-D array"),
    (dict(box=(0, 1, 0)), ValueError, r"box must be \(xmin, xmax, ymin, ymax\)"),
    (dict(contacts=[1, 2]), TypeError, "contacts must be a dict"),
    (dict(contacts={"a": [0]}), ValueError, "contacts: missing array 'b'"),
    (dict(contacts={"a": [0], "b": [-1], "force": [1]}), ValueError, "unknown key 'force'"),
    (dict(contacts={"a": [0], "b": [-1, -2]}), ValueError, r"contacts\['b'\] has 2 entries, 'a' has 1"),
    (dict(contacts={"a": [0], "b": [-1], "normal_force": [1, 2]}), ValueError, r"contacts\['normal_force'\] has 2"),
    (dict(contacts={"a": [0], "b": [-1], "point": [[0, 0], [1, 1]]}), ValueError, r"contacts\['point'\] has 2 rows"),
    (dict(contacts={"a": [0], "b": [-1], "state": [1.5]}), ValueError, r"contacts\['state'\]\[0\] must be 0, 1 or 2"),
    (dict(contacts={"a": [3], "b": [-1]}), ValueError, "contact 0"),
    (dict(xy=np.array([[0, 0], [0, 1], [1, 1], [1, 0]], float)), ValueError, "counter-clockwise|clockwise"),
    (dict(rotation_rad=[0, 0]), ValueError, "rotation_rad"),
])
def test_snapshot_errors(kwargs, exc, match):
    base = dict(xy=np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float), vertex_begin=[0, 4])
    base.update(kwargs)
    with pytest.raises(exc, match=match):
        an.Snapshot(**base)


def test_snapshot_index_errors():
    s = square_lattice(1, 2, 1.0, 0.5, 4, contacts=False)
    with pytest.raises(IndexError, match="particle 2 does not exist"):
        s.particle_vertices(2)
    with pytest.raises(IndexError):
        an.particle_area(s, -1)
    with pytest.raises(ValueError, match="radius\\[0\\] must be positive"):
        an.regular_polygon_snapshot([[0, 0]], -1.0, 6)
    with pytest.raises(ValueError, match="sides\\[0\\] must be an integer >= 3"):
        an.regular_polygon_snapshot([[0, 0]], 1.0, 2)
    with pytest.raises(ValueError, match="radius has 2 entries for 1 centres"):
        an.regular_polygon_snapshot([[0, 0]], [1.0, 2.0], 6)


# Porosity: square lattice of n-gons ----------------------------------------------------------

@pytest.mark.parametrize("sides", [6, 8, 11])
def test_voronoi_porosity_of_a_square_lattice(sides):
    """Each Voronoi cell of a square lattice of spacing a is the a x a square: n_i = n = 1 - A/a^2
    with A = (n/2) r^2 sin(2 pi / n)."""
    a, r = 0.02, 0.0095
    s = square_lattice(4, 3, a, r, sides, contacts=False)
    vp = an.voronoi_porosity(s, an.VoronoiOptions(weighting=an.CellWeighting.voronoi))
    exact = 1 - ngon_area(sides, r) / (a * a)
    assert not vp.weighted
    np.testing.assert_allclose(vp.cell_area, a * a, rtol=1e-12)
    np.testing.assert_allclose(vp.porosity, exact, rtol=1e-12)
    assert vp.global_porosity == pytest.approx(exact, rel=1e-12)
    assert vp.global_void_ratio == pytest.approx(exact / (1 - exact), rel=1e-12)
    assert vp.cell_area_sum == pytest.approx(vp.box_area) and vp.box_area == pytest.approx(12 * a * a)
    assert vp.cell(0).shape == (4, 2) and vp.cell_xy.shape[1] == 2 and len(vp.cell_begin) == 13
    assert an.void_ratio_from_porosity(0.2) == pytest.approx(0.25)
    assert an.porosity_from_void_ratio(0.25) == pytest.approx(0.2)
    with pytest.raises(IndexError):
        vp.cell(12)
    outside = an.regular_polygon_snapshot([[0.5, 0.5], [5, 0.5]], 0.4, 6, box=(0, 2, 0, 1))
    with pytest.raises(ValueError, match="outside the box"):
        an.voronoi_porosity(outside)


# Packing and fabric --------------------------------------------------------------------------

def test_packing_of_a_square_lattice():
    """Interior particles of a square lattice: 4 neighbours, gaps of 90 deg -> square; branch
    vectors at 0 and 90 deg; fabric isotropic (a = 0)."""
    s = square_lattice(3, 3, 1.0, 0.5, 8)
    bv = an.branch_vectors(s)
    assert len(bv) == 12 and set(np.degrees(bv.orientation_rad).round(9)) == {0.0, 90.0}
    np.testing.assert_allclose(bv.length, 1.0)
    assert np.all(bv.a < bv.b) and bv.vector.shape == (12, 2)
    fab = an.fabric_tensor(bv)
    assert fab.xx == pytest.approx(0.5) and fab.yy == pytest.approx(0.5) and fab.anisotropy == pytest.approx(0, abs=1e-12)
    np.testing.assert_allclose(fab.tensor, [[0.5, 0], [0, 0.5]], atol=1e-12)
    pa = an.packing_angles(s)
    centre = 4
    assert pa.classes[centre] == int(an.PackingClass.square)
    np.testing.assert_allclose(np.degrees(pa.gaps_of_rad(centre)), [90, 90, 90, 90])
    assert math.degrees(pa.axis_half_angle_rad[centre]) == pytest.approx(45)
    summ = an.summarize(pa)
    assert summ.square >= 1 and summ.triangular == 0
    hist = an.orientation_histogram(bv, 4)
    np.testing.assert_allclose(hist.counts, [6, 0, 6, 0]) and hist.total == 12
    np.testing.assert_allclose(np.degrees(hist.edges_rad), [0, 45, 90, 135, 180])
    z = an.coordination(s)
    assert z.particle_pairs == 12 and z.z == pytest.approx(24 / 9)
    assert z.rattlers == 0 and not z.rattler.any() and list(z.partners) == [2, 3, 2, 3, 4, 3, 2, 3, 2]
    with pytest.raises(ValueError):
        an.orientation_histogram(bv, 0)
    with pytest.raises(ValueError):
        an.packing_angles(s, an.PackingAngleOptions(tolerance_rad=1.0))


def test_packing_of_a_triangular_lattice():
    s = triangular_lattice(5, 5, 1.0)
    pa = an.packing_angles(s)
    interior = [k for k in range(25) if len(pa.gaps_of_rad(k)) == 6]
    assert interior
    for k in interior:
        assert pa.classes[k] == int(an.PackingClass.triangular)
        np.testing.assert_allclose(np.degrees(pa.gaps_of_rad(k)), 60.0)
        assert math.degrees(pa.median_gap_rad[k]) == pytest.approx(60)
        assert math.degrees(pa.axis_half_angle_rad[k]) == pytest.approx(30)  # the paper's alpha
    bv = an.branch_vectors(s)
    assert set(np.degrees(bv.orientation_rad).round(6)) == {0.0, 60.0, 120.0}


# Neighbours, rotation, statistics -------------------------------------------------------------

def test_neighbours():
    adj = an.delaunay_neighbours([[0, 0], [1, 0], [0, 1], [1.1, 1.2]])
    assert len(adj) == 4 and list(adj.begin)[0] == 0 and len(adj.index) == adj.begin[-1]
    assert set(adj.of(0)) == {1, 2}  # 0-3 is not a Delaunay edge of this quadrilateral
    assert len(adj.hidden) == 0
    pw = an.power_neighbours([[0, 0], [1, 0], [0.5, 0.01]], [0.01, 0.01, 1e-8])
    assert len(pw) == 3
    with pytest.raises(ValueError, match="points 0 and 1 coincide"):
        an.delaunay_neighbours([[0, 0], [0, 0], [1, 1]])
    with pytest.raises(IndexError):
        adj.of(4)


def test_rotation_increments_and_statistics():
    pts = np.array([[0, 0], [1, 0], [2, 0]], float)
    b = an.regular_polygon_snapshot(pts, 0.4, 5)
    a = an.Snapshot(b.xy, b.vertex_begin, b.centroid, [0.1, -0.2, 7.0], b.box)
    np.testing.assert_allclose(an.rotation_increments_rad(b, a), [0.1, -0.2, 7.0])  # unwrapped: 7 rad kept
    st = an.rotation_statistics([0.1, -0.2, 7.0])
    assert st.count == 3 and st.mean_rad == pytest.approx(6.9 / 3) and st.max_rad == 7.0 and st.min_rad == -0.2
    assert st.mean_abs_rad == pytest.approx(7.3 / 3) and st.fraction_ccw == pytest.approx(2 / 3)
    assert an.percentile([0, 1, 2, 3], 0.5) == pytest.approx(1.5)
    with pytest.raises(ValueError):
        an.rotation_statistics([])
    with pytest.raises(ValueError):
        an.percentile([1.0], 2.0)
    with pytest.raises(ValueError):
        an.rotation_increments_rad(b, an.regular_polygon_snapshot(pts[:2], 0.4, 5))


# Local strain and shear band ------------------------------------------------------------------

def test_local_strain_is_exact_for_an_affine_field():
    rng = np.random.default_rng(3)
    x = rng.uniform(0, 1, size=(40, 2))
    L = np.array([[0.01, 0.004], [-0.002, -0.02]])
    y = x + x @ L.T
    ls = an.local_strain(x, y)
    assert ls.valid.all() and ls.gradient.shape == (40, 2, 2)
    np.testing.assert_allclose(ls.gradient, np.broadcast_to(L, (40, 2, 2)), atol=1e-12)
    eps = 0.5 * (L + L.T)
    np.testing.assert_allclose(ls.eps_xx, eps[0, 0]) and np.testing.assert_allclose(ls.eps_xy, eps[0, 1])
    np.testing.assert_allclose(ls.volumetric, -(eps[0, 0] + eps[1, 1]))  # compression positive
    np.testing.assert_allclose(ls.deviatoric, 2 * math.hypot((eps[0, 0] - eps[1, 1]) / 2, eps[0, 1]))
    np.testing.assert_allclose(ls.spin_rad, (L[1, 0] - L[0, 1]) / 2)
    # From snapshots: the centroids are the positions.
    s0 = an.regular_polygon_snapshot(x, 0.001, 6, box=(-1, 2, -1, 2))
    s1 = an.regular_polygon_snapshot(y, 0.001, 6, box=(-1, 2, -1, 2))
    np.testing.assert_allclose(an.local_strain(s0, s1).gradient[0], L, atol=1e-12)
    with pytest.raises(TypeError, match="two Snapshots or two"):
        an.local_strain(s0, y)
    with pytest.raises(ValueError):
        an.local_strain(x, y[:-1])


def test_shear_band_of_a_simple_shear_band():
    """Grains on a grid; a band at 30 deg through the centre slips (simple shear of amount 0.02
    inside, rigid outside): the detected band has that inclination."""
    g = np.linspace(0, 1, 41)
    x = np.array([[u, v] for u in g for v in g])
    theta = math.radians(30)
    t, n = np.array([math.cos(theta), math.sin(theta)]), np.array([-math.sin(theta), math.cos(theta)])
    off = (x - 0.5) @ n
    h = 0.08
    slip = np.clip(off + h / 2, 0, h) * 0.02  # displacement along t, continuous, sheared inside
    y = x + slip[:, None] * t[None, :]
    ls = an.local_strain(x, y)
    field = an.band_indicator(ls)
    res = an.detect_shear_bands(x, field)
    assert len(res.bands) == 1 and res.selected.dtype == bool
    b = res.bands[0]
    assert math.degrees(an.inclination_to_minor_axis_rad(b.angle_rad)) == pytest.approx(30, abs=1.0)
    assert b.thickness == pytest.approx(h, rel=0.5) and len(b.members) > 0
    th = an.band_theory_angles(math.radians(40), math.radians(10))
    assert (math.degrees(th.mohr_coulomb_rad), math.degrees(th.roscoe_rad), math.degrees(th.arthur_rad)) == pytest.approx((65, 50, 57.5))
    assert an.inclination_to_minor_axis_rad(math.radians(150)) == pytest.approx(math.radians(30))
    with pytest.raises(ValueError):
        an.detect_shear_bands(x, field, an.ShearBandOptions(bands=3))
    with pytest.raises(ValueError):
        an.detect_shear_bands(x, field[:-1])
    spun = an.band_indicator(ls, rotation_increments_rad=np.full(len(x), 0.01), rotation_weight_per_rad=2.0)
    np.testing.assert_array_equal(spun, field)  # a uniform spin is its own median
    with pytest.raises(ValueError):
        an.band_indicator(ls, np.zeros(3), 1.0)


def _grid_with_noise(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    g = np.linspace(0, 1, 31)
    return np.array([[u, v] for u in g for v in g]) + rng.uniform(-0.005, 0.005, size=(31 * 31, 2))


@pytest.mark.parametrize("kind", ["simple shear", "pure shear", "uniform plus noise"])
def test_homogeneous_fields_have_no_significant_band(kind):
    """Homogeneous deformation: a candidate strip is fitted (what the detector used to report
    as the band) but the permutation test finds it within shuffled fields' and says why."""
    rng = np.random.default_rng(7)
    x = _grid_with_noise(5)
    if kind == "uniform plus noise":
        field = 0.01 * (1 + 0.2 * rng.uniform(-0.5, 0.5, len(x)))
    else:
        L = np.array([[0, 0.01], [0, 0]]) if kind == "simple shear" else np.array([[0.005, 0], [0, -0.005]])
        y = x + (x - 0.5) @ L.T + 0.01 * (1 / 30) * 0.5 * rng.uniform(-0.5, 0.5, size=x.shape)
        field = an.band_indicator(an.local_strain(x, y))
    res = an.detect_shear_bands(x, field)
    assert len(res.bands) == 1  # the candidate
    assert not res.significant and not res.bands[0].significant
    assert res.p_value > 0.01 and res.permutations == 199
    assert res.reason.startswith("no localisation")
    assert 0 <= res.null_median <= res.null_q95 <= res.null_q99 <= 1
    assert res.specimen_size == pytest.approx(1.0, abs=0.02)


@pytest.mark.parametrize("theta_deg", [30, 52, 60])
def test_noisy_band_is_significant_at_its_angle_and_width(theta_deg):
    x = _grid_with_noise(theta_deg)
    theta = math.radians(theta_deg)
    t, n = np.array([math.cos(theta), math.sin(theta)]), np.array([-math.sin(theta), math.cos(theta)])
    h = 0.12
    slip = np.clip((x - 0.5) @ n + h / 2, 0, h) * 0.02
    rng = np.random.default_rng(theta_deg)
    y = x + slip[:, None] * t[None, :] + 0.02 * (1 / 30) * rng.uniform(-0.5, 0.5, size=x.shape)
    res = an.detect_shear_bands(x, an.band_indicator(an.local_strain(x, y)))
    b = res.bands[0]
    assert res.significant and b.significant and res.reason == ""
    assert res.p_value == pytest.approx(1 / 200) and b.p_value == res.p_value
    assert res.statistic == b.explained_variance > 2 * res.null_q99
    assert math.degrees(an.inclination_to_minor_axis_rad(b.angle_rad)) == pytest.approx(theta_deg, abs=2.0)
    assert b.thickness == pytest.approx(h, abs=2 / 30)
    # Seeded: the same call gives the same null; permutations=0 tests nothing.
    again = an.detect_shear_bands(x, an.band_indicator(an.local_strain(x, y)))
    assert (again.null_median, again.null_q99) == (res.null_median, res.null_q99)
    off = an.detect_shear_bands(x, an.band_indicator(an.local_strain(x, y)), an.ShearBandOptions(permutations=0))
    assert not off.significant and math.isnan(off.p_value) and "not tested" in off.reason
    # The width rule: the same band is diffuse in a specimen rule of 10 % of its side.
    narrow = an.detect_shear_bands(x, an.band_indicator(an.local_strain(x, y)),
                                   an.ShearBandOptions(max_thickness_fraction=0.1, permutations=19))
    assert not narrow.significant and "thickness" in narrow.reason


# Macro and force balance ----------------------------------------------------------------------

def test_macro_angles():
    assert math.degrees(an.friction_angle_rad(3.0, 1.0)) == pytest.approx(30)  # sin phi = 2/4
    assert an.friction_angle_from_deviator_rad(2.0, 1.0) == pytest.approx(an.friction_angle_rad(3.0, 1.0))
    pk = an.peak_friction_angle([1.0, 2.0, 1.5], [1.0, 1.0, 1.0])
    assert pk.index == 1 and pk.angle_rad == pytest.approx(math.radians(30))
    assert an.dilatancy_angle_from_slope_rad(0.0) == 0.0
    assert math.sin(an.dilatancy_angle_from_slope_rad(-1.0)) == pytest.approx(1 / 3)
    e1 = np.linspace(0, 0.01, 11)
    fit = an.dilatancy_fit(e1, -0.5 * e1 + 0.001)
    assert fit.slope == pytest.approx(-0.5) and fit.intercept == pytest.approx(0.001) and fit.samples == 11
    assert math.sin(fit.angle_rad) == pytest.approx(0.5 / 2.5)
    rc = an.rowe_check(3.0, 1.0, 0.0, math.radians(25))
    assert rc.stress_ratio == 3.0 and rc.dilatancy_ratio == 1.0 and rc.above_phi_mu
    assert an.rowe_stress_ratio(math.radians(30), 0.0) == pytest.approx(3.0)
    with pytest.raises(ValueError):
        an.friction_angle_rad(1.0, -1.0)
    with pytest.raises(ValueError):
        an.dilatancy_angle_from_slope_rad(1.0)
    with pytest.raises(ValueError):
        an.dilatancy_fit([0, 1], [0, 1])


def test_force_balance_closed_forms():
    L, U = an.ForceBalanceMode.loading, an.ForceBalanceMode.unloading
    assert an.critical_load_ratio(math.radians(30), math.radians(15), L) == pytest.approx(2 + math.sqrt(3))
    assert an.critical_load_ratio(math.radians(45), math.radians(15), L) == pytest.approx(math.sqrt(3))
    assert an.critical_load_ratio(math.radians(35), math.radians(15), U) == pytest.approx(math.tan(math.radians(50)))
    assert an.critical_load_ratio(math.radians(20), math.radians(25), L) == math.inf  # self-locked
    a, p = math.radians(30), math.radians(15)
    assert an.contact_force(1.0, a, p, L) == pytest.approx(1 / (2 * math.cos(a) * (1 + math.tan(a) * math.tan(p))))
    assert an.loading_packing_angle_rad(2 + math.sqrt(3), p) == pytest.approx(a)
    rows = an.paper_force_balance_table()
    assert len(rows) == 8 and rows[0].paper_value == 3.732 and rows[0].value == pytest.approx(3.732, abs=1e-3)
    assert isinstance(rows[0].label, str) and "cot" in rows[0].closed_form
    assert (math.degrees(rows[0].alpha_rad), math.degrees(rows[0].phi_rad)) == pytest.approx((30, 15))
    with pytest.raises(ValueError):
        an.critical_load_ratio(0.0, p, L)


# From a live test and from a saved frame -------------------------------------------------------

def test_snapshot_from_world_matches_the_frame_writer():
    test = dda.BiaxialTest(dda.BiaxialConfig(strain_per_step=5e-5))
    test.consolidate()
    s = an.snapshot_from_world(test)
    h = test.history
    sample = dda.BiaxialSample(**{k: h[-1][k].item() for k in h.dtype.names})
    frame = json.loads(dda.frame_json(test, sample))
    f = an.snapshot_from_frame(frame)
    np.testing.assert_allclose(s.xy, f.xy, rtol=0, atol=0)
    np.testing.assert_array_equal(s.vertex_begin, f.vertex_begin)
    np.testing.assert_allclose(s.box, f.box)
    for k in ("a", "b", "state"):
        np.testing.assert_array_equal(s.contacts[k], f.contacts[k])
    for k in ("normal_force", "shear_force", "point", "normal"):
        np.testing.assert_allclose(s.contacts[k], f.contacts[k], rtol=1e-12, atol=1e-15)
    assert set(s.contacts["b"][s.contacts["b"] < 0]) <= {-1, -2, -3, -4} and (s.contacts["a"] >= 0).all()
    assert an.closed(s).sum() > 0
    vp = an.voronoi_porosity(s)
    assert vp.global_porosity == pytest.approx(h[-1]["porosity"], abs=2e-3)
    # The test's World read as any scene: its fixed and prescribed blocks are the walls.
    walls = [i for i, m in enumerate(test.world.block_models)
             if m == dda.BlockModel.Fixed or test.world.prescribed_masks[i] != 0]
    plain = an.snapshot_from_world(test.world)
    assert plain.wall_count == len(walls) >= 1 and plain.particle_count == test.world.block_count - len(walls)
    with pytest.raises(TypeError, match="expected a BiaxialTest or a World"):
        an.snapshot_from_world(test.history)


# Stubs -----------------------------------------------------------------------------------------

def test_analysis_stub_names_match():
    tree = ast.parse((PKG / "analysis.pyi").read_text())
    top = set()
    classes: dict[str, set[str]] = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            top.add(node.name)
            classes[node.name] = {i.name for i in node.body if isinstance(i, ast.FunctionDef)} | {
                i.target.id for i in node.body if isinstance(i, ast.AnnAssign)}
        elif isinstance(node, ast.FunctionDef):
            top.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            top.add(node.target.id)
    top = {n for n in top if not n.startswith("_")}
    assert top == set(an.__all__)
    for name in top:
        obj = getattr(an, name)
        if inspect.isclass(obj) and name in classes:
            runtime = {n for n in dir(obj) if not n.startswith("_")}
            stub = {n for n in classes[name] if not n.startswith("_")}
            if hasattr(obj, "__members__"):
                stub |= {"name", "value"}  # enums: name and value come from _Enum in the stub
            assert runtime - stub == set(), f"{name}: missing from analysis.pyi"
            assert stub - runtime == set(), f"{name}: in analysis.pyi but not in the class"
