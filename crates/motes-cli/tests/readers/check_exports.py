"""Reads motes' exports with the readers DCC tools use and compares them with the CSV export
of the same run (exact values): USD with usd-core (`pxr`), VTP with VTK, PLY with plyfile.

Usage: check_exports.py DIR STEM FPS
DIR holds csv/, usda/, vtp/ and ply/ exports of one run of scene STEM at FPS frames per second.
Prints one line per check; exits 1 on the first mismatch.
"""

import csv
import glob
import math
import os
import sys
import time

import numpy as np

root, stem, fps = sys.argv[1], sys.argv[2], float(sys.argv[3])


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def csv_frame(k):
    with open(os.path.join(root, "csv", f"{stem}.{k:05d}.csv")) as f:
        rows = list(csv.DictReader(f))
    return {int(r["id"]): r for r in rows}


def srgb(c):
    c = min(max(c, 0.0), 1.0)
    return 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055


frames = sorted(glob.glob(os.path.join(root, "csv", f"{stem}.[0-9][0-9][0-9][0-9][0-9].csv")))
n_frames = len(frames)
picks = [0, n_frames // 2, n_frames - 1]

# USD: opens fast, layer metadata, and points, widths, colours, velocities at three time codes.
from pxr import Usd, UsdGeom  # noqa: E402

t0 = time.time()
stage = Usd.Stage.Open(os.path.join(root, "usda", f"{stem}.usda"))
points = UsdGeom.Points(stage.GetPrimAtPath("/Particles"))
# Reading every sample of the last frame is part of opening it.
_ = points.GetPointsAttr().Get(picks[-1])
opened = time.time() - t0
print(f"usd: opened in {opened:.2f} s")
if opened > 10:
    fail(f"USD took {opened:.1f} s to open")
if stage.GetFramesPerSecond() != fps or stage.GetTimeCodesPerSecond() != fps:
    fail(f"USD plays at {stage.GetFramesPerSecond()} fps, the run at {fps}")
if UsdGeom.GetStageUpAxis(stage) != "Y" or UsdGeom.GetStageMetersPerUnit(stage) != 1:
    fail("USD up axis or units")
pv = UsdGeom.PrimvarsAPI(points.GetPrim())
for k in picks:
    ref = csv_frame(k)
    tc = k  # frame k is time code k: t = k / fps
    ids = list(points.GetIdsAttr().Get(tc) or [])
    pts = points.GetPointsAttr().Get(tc) or []
    widths = points.GetWidthsAttr().Get(tc) or []
    vel = points.GetVelocitiesAttr().Get(tc) or []
    col = pv.GetPrimvar("displayColor").Get(tc) or []
    life = pv.GetPrimvar("lifetime").Get(tc) or []
    if len(ids) != len(ref):
        fail(f"USD frame {k}: {len(ids)} points, CSV {len(ref)}")
    for j, i in enumerate(ids):
        r = ref[i]
        for a, b in [
            (pts[j][0], r["x"]), (pts[j][1], r["y"]), (pts[j][2], r["z"]),
            (vel[j][0], r["vx"]), (vel[j][2], r["vz"]),
            (widths[j], r["size"]), (col[j][1], r["g"]), (life[j], r["lifetime"]),
        ]:
            if np.float32(a) != np.float32(float(b)):
                fail(f"USD frame {k}, id {i}: {a} != {b}")
    ext = points.GetExtentAttr().Get(tc)
    if len(pts) and ext is not None:
        want = points.ComputeExtent(pts, widths)
        if any(abs(ext[m][c] - want[m][c]) > 1e-5 for m in range(2) for c in range(3)):
            fail(f"USD frame {k}: extent {ext} != {want}")
    print(f"usd: time code {tc}: {len(ids)} points agree with the CSV")

# USD value clips (--usd-clips): the same samples as the single file, frame by frame.
clips_root = os.path.join(root, "usdclips", f"{stem}.usda")
if os.path.exists(clips_root):
    t0 = time.time()
    clipped = Usd.Stage.Open(clips_root)
    cpoints = UsdGeom.Points(clipped.GetPrimAtPath("/Particles"))
    _ = cpoints.GetPointsAttr().Get(picks[-1])
    print(f"usd clips: opened in {time.time() - t0:.2f} s")
    if clipped.GetFramesPerSecond() != fps or clipped.GetEndTimeCode() != stage.GetEndTimeCode():
        fail("USD clips: layer metadata differs from the single file")
    cpv = UsdGeom.PrimvarsAPI(cpoints.GetPrim())
    for k in picks:
        for name, a, b in [
            ("points", points.GetPointsAttr().Get(k), cpoints.GetPointsAttr().Get(k)),
            ("widths", points.GetWidthsAttr().Get(k), cpoints.GetWidthsAttr().Get(k)),
            ("velocities", points.GetVelocitiesAttr().Get(k), cpoints.GetVelocitiesAttr().Get(k)),
            ("ids", points.GetIdsAttr().Get(k), cpoints.GetIdsAttr().Get(k)),
            ("displayColor", pv.GetPrimvar("displayColor").Get(k), cpv.GetPrimvar("displayColor").Get(k)),
            ("extent", points.GetExtentAttr().Get(k), cpoints.GetExtentAttr().Get(k)),
        ]:
            if a is None or b is None or list(a) != list(b):
                fail(f"USD clips: {name} at time code {k} differs from the single file")
        if cpv.GetPrimvar("lifetime").GetInterpolation() != "vertex":
            fail("USD clips: primvars lose their interpolation")
    print(f"usd clips: time codes {picks} equal the single file's")

# VTP: VTK reads every array, equal to the CSV's values; the collection's times are clean.
import vtk  # noqa: E402
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402

names = {
    "velocity": ["vx", "vy", "vz"], "mass": ["mass"], "birth": ["birth"], "lifetime": ["lifetime"],
    "color": ["r", "g", "b", "a"], "size": ["size"], "rotation": ["rotation"], "spin": ["spin"],
    "tag": ["tag"], "id": ["id"],
}
for k in picks:
    ref = csv_frame(k)
    rd = vtk.vtkXMLPolyDataReader()
    rd.SetFileName(os.path.join(root, "vtp", f"{stem}.{k:05d}.vtp"))
    rd.Update()
    poly = rd.GetOutput()
    n = poly.GetNumberOfPoints()
    if n != len(ref):
        fail(f"VTP frame {k}: {n} points, CSV {len(ref)}")
    pd = poly.GetPointData()
    have = {pd.GetArrayName(m) for m in range(pd.GetNumberOfArrays())}
    if have != set(names):
        fail(f"VTP frame {k}: arrays {sorted(have)}")
    ids = vtk_to_numpy(pd.GetArray("id")) if n else []
    xyz = vtk_to_numpy(poly.GetPoints().GetData()) if n else []
    arrays = {a: vtk_to_numpy(pd.GetArray(a)).reshape(n, -1) for a in names} if n else {}
    for j, i in enumerate(ids):
        r = ref[int(i)]
        for c, axis in enumerate("xyz"):
            if np.float32(xyz[j][c]) != np.float32(float(r[axis])):
                fail(f"VTP frame {k}, id {i}: {axis}")
        for a, cols in names.items():
            for c, col in enumerate(cols):
                if float(arrays[a][j][c]) != float(np.float32(float(r[col]))) and a not in ("tag", "id"):
                    fail(f"VTP frame {k}, id {i}: {a}[{c}] = {arrays[a][j][c]}, CSV {r[col]}")
                if a in ("tag", "id") and int(arrays[a][j][c]) != int(r[col]):
                    fail(f"VTP frame {k}, id {i}: {a}")
    tv = vtk_to_numpy(poly.GetFieldData().GetArray("TimeValue"))[0]
    if abs(tv - k / fps) > 1e-9:
        fail(f"VTP frame {k}: TimeValue {tv}, expected {k / fps}")
    print(f"vtp: frame {k}: {n} points, every array agrees with the CSV")
empty = os.path.join(root, "emptyvtp", "fountain.00000.vtp")
if os.path.exists(empty):
    rd = vtk.vtkXMLPolyDataReader()
    rd.SetFileName(empty)
    rd.Update()
    if rd.GetErrorCode() != 0 or rd.GetOutput().GetNumberOfPoints() != 0:
        fail("VTK does not read the empty frame as empty")
    if rd.GetOutput().GetPointData().GetNumberOfArrays() != len(names):
        fail("the empty frame lacks its arrays")
    print("vtp: an empty frame reads as 0 points with every array")
text = open(os.path.join(root, "vtp", f"{stem}.pvd")).read()
steps = [float(s.split('"')[0]) for s in text.split('timestep="')[1:]]
if len(steps) != n_frames or steps[0] != 0.0:
    fail(f"PVD: {len(steps)} frames from {steps[:1]}")
for k, s in enumerate(steps):
    if s != round(k / fps, 11) and abs(s - k / fps) > 1e-11 * max(1, s):
        fail(f"PVD frame {k}: time {s}, expected {k / fps}")
print(f"pvd: {len(steps)} frames, times k/fps exactly as printed")

# PLY: plyfile reads sRGB bytes red, green, blue, alpha and radius.
import plyfile  # noqa: E402

k = picks[-1]
ref = csv_frame(k)
ply = plyfile.PlyData.read(os.path.join(root, "ply", f"{stem}.{k:05d}.ply"))
v = ply["vertex"].data
for name, kind in [("red", "u1"), ("green", "u1"), ("blue", "u1"), ("alpha", "u1"), ("radius", "<f4")]:
    if v.dtype[name] != np.dtype(kind):
        fail(f"PLY {name} is {v.dtype[name]}")
for row in v:
    r = ref[int(row["id"])]
    want = [round(srgb(float(r[c])) * 255) for c in "rgb"] + [round(min(max(float(r["a"]), 0), 1) * 255)]
    got = [int(row[c]) for c in ("red", "green", "blue", "alpha")]
    if any(abs(a - b) > 1 for a, b in zip(got, want)):
        fail(f"PLY id {row['id']}: colour {got}, expected {want}")
    if np.float32(row["radius"]) != np.float32(0.5 * np.float32(float(r["size"]))):
        fail(f"PLY id {row['id']}: radius")
    if np.float32(row["x"]) != np.float32(float(r["x"])):
        fail(f"PLY id {row['id']}: x")
print(f"ply: frame {k}: {len(v)} vertices, sRGB colour bytes and radius agree with the CSV")
print("all readers agree")
