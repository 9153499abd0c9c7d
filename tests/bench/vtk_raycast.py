#!/usr/bin/env python3
"""VTK's CPU ray caster (vtkFixedPointVolumeRayCastMapper) on the scenes `depthcue bench
raycast --export DIR` wrote: same volume, transfer function, camera, step and threads. Prints,
per setting, VTK's RMSE and max error against DepthCue's 1/8-voxel reference (on [0,1] RGB)
beside VTK's median ms per frame (wall clock of a whole Render(), the mapper's own
TimeToDraw, and the CPU time of all threads during Render()), and the process's peak memory;
"self" columns: the error against VTK's own render at the reference step (what VTK's sampling
costs it, apart from its shading and classification differing from DepthCue's).

Needs Debian's python3-vtk9 and an X display (run under `xvfb-run -a`). Usage:
  depthcue bench raycast --export DIR
  xvfb-run -a /usr/bin/python3 tests/bench/vtk_raycast.py DIR [--frames N] [--json]
"""
import argparse
import json
import os
import resource
import statistics
import sys
import time

import numpy as np
import vtk
from vtk.util import numpy_support

VTK_TYPES = {"u8": np.uint8, "i16": np.int16, "u16": np.uint16, "f32": np.float32}


def load_volume(folder, d):
    data = np.fromfile(os.path.join(folder, d["file"]), dtype=VTK_TYPES[d["type"]])
    nx, ny, nz = d["dims"]
    img = vtk.vtkImageData()
    img.SetDimensions(nx, ny, nz)
    img.SetSpacing(*d["spacing"])
    img.SetOrigin(*d["origin"])
    arr = numpy_support.numpy_to_vtk(data, deep=True)
    arr.SetName("scalars")
    img.GetPointData().SetScalars(arr)
    return img


def volume_property(d, phong, shading):
    # The transfer function is stated in physical values; VTK sees stored ones.
    slope, intercept = d["slope"], d["intercept"]
    tf = d["tf"]
    colour = vtk.vtkColorTransferFunction()
    for v, r, g, b in tf["colour"]:
        colour.AddRGBPoint((v - intercept) / slope, r, g, b)
    opacity = vtk.vtkPiecewiseFunction()
    for v, a in tf["opacity"]:
        opacity.AddPoint((v - intercept) / slope, a)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(colour)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()
    # Opacities are stated per reference spacing, as DepthCue's α' = 1 − (1 − α)^(Δs/Δs₀).
    prop.SetScalarOpacityUnitDistance(tf.get("reference_spacing", 1.0))
    if shading:
        prop.ShadeOn()
        prop.SetAmbient(phong["ambient"])
        prop.SetDiffuse(phong["diffuse"])
        prop.SetSpecular(phong["specular"])
        prop.SetSpecularPower(phong["shininess"])
    else:
        prop.ShadeOff()
    return prop


def grab(window, w, h):
    w2i = vtk.vtkWindowToImageFilter()
    w2i.SetInput(window)
    w2i.SetInputBufferTypeToRGB()
    w2i.ReadFrontBufferOff()
    w2i.Update()
    out = w2i.GetOutput()
    a = numpy_support.vtk_to_numpy(out.GetPointData().GetScalars()).reshape(h, w, 3)
    return a[::-1].astype(np.float64) / 255.0  # VTK rows run bottom-up


def run_case(folder, scene, d, img, case, step, frames, images=None, self_ref=None):
    w, h = scene["width"], scene["height"]
    mapper = vtk.vtkFixedPointVolumeRayCastMapper()
    mapper.SetInputData(img)
    mapper.SetNumberOfThreads(scene["threads"])
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetImageSampleDistance(1.0)
    mapper.SetSampleDistance(step * min(d["spacing"]))
    vol = vtk.vtkVolume()
    vol.SetMapper(mapper)
    vol.SetProperty(volume_property(d, scene["phong"], case["shading"]))
    ren = vtk.vtkRenderer()
    ren.SetBackground(0, 0, 0)
    ren.AddVolume(vol)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(w, h)
    win.AddRenderer(ren)
    cam = ren.GetActiveCamera()
    c = case["camera"]
    cam.SetPosition(*c["position"])
    cam.SetFocalPoint(*c["focal"])
    cam.SetViewUp(*c["up"])
    cam.SetViewAngle(c["fov"])
    cam.SetClippingRange(0.01 * c["distance"], 4.0 * c["distance"])  # as DepthCue's orbit camera
    ren.ResetCameraClippingRange = lambda *a: None
    win.Render()  # warm-up: VTK builds its gradient and min-max tables here
    wall, draw, cpu = [], [], []
    for _ in range(frames):
        cam.Modified()
        c0 = time.process_time()  # CPU of all the process's threads: less noisy on a busy host
        t0 = time.perf_counter()
        win.Render()
        wall.append(1e3 * (time.perf_counter() - t0))
        cpu.append(1e3 * (time.process_time() - c0))
        draw.append(1e3 * mapper.GetTimeToDraw())
    got = grab(win, w, h)
    if images:
        png = vtk.vtkPNGWriter()
        png.SetFileName(os.path.join(images, "vtk_%s_%s_%s_%g.png" % (
            d["name"], "fifth" if case["coverage"] == "1/5" else "twothirds",
            "shaded" if case["shading"] else "unshaded", step)))
        w2i = vtk.vtkWindowToImageFilter()
        w2i.SetInput(win)
        w2i.ReadFrontBufferOff()
        png.SetInputConnection(w2i.GetOutputPort())
        png.Write()
    ref = np.fromfile(os.path.join(folder, case["reference"]), dtype=np.float32)
    ref = ref.reshape(h, w, 4)[..., :3].astype(np.float64)
    diff = got - ref
    self_err = {}
    if self_ref is not None:
        sd = got - self_ref
        self_err = {"self_rmse": float(np.sqrt(np.mean(sd * sd))), "self_max": float(np.max(np.abs(sd)))}
    return got, {**self_err,
        "dataset": d["name"], "coverage": case["coverage"], "shading": case["shading"],
        "step": step, "rmse": float(np.sqrt(np.mean(diff * diff))),
        "max": float(np.max(np.abs(diff))), "median_ms": statistics.median(wall),
        "mapper_ms": statistics.median(draw), "cpu_ms": statistics.median(cpu),
        "peak_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("folder")
    ap.add_argument("--frames", type=int, default=0, help="timed frames (default: the scene's)")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--images", default=None, help="also write VTK's images as PNG here")
    ap.add_argument("--steps", default="", help="comma-separated subset of the scene's steps")
    a = ap.parse_args()
    with open(os.path.join(a.folder, "scene.json")) as f:
        scene = json.load(f)
    frames = a.frames or scene["frames"]
    steps = [float(x) for x in a.steps.split(",")] if a.steps else scene["steps"]
    rows = []
    for d in scene["datasets"]:
        img = load_volume(a.folder, d)
        for case in d["cases"]:
            # VTK's own fine-step image: its error against itself, free of model differences.
            own, _ = run_case(a.folder, scene, d, img, case, scene["reference_step"], 1)
            for step in steps:
                rows.append(run_case(a.folder, scene, d, img, case, step, frames, a.images, own)[1])
                if not a.json:
                    print("# done:", json.dumps(rows[-1]), flush=True)  # survives an abort
    if a.json:
        print(json.dumps({"rows": rows}, indent=2))
        return 0
    print(f"VTK {vtk.vtkVersion.GetVTKVersion()} vtkFixedPointVolumeRayCastMapper, "
          f"{scene['width']}x{scene['height']}, {scene['threads']} threads, median of {frames} "
          f"frames; error vs DepthCue's {scene['reference_step']}-voxel reference on [0,1] RGB")
    print(f"{'dataset':<14} {'cover':<5} {'shade':<5} {'step':<6} {'RMSE':<9} {'max':<9} "
          f"{'median ms':<10} {'mapper ms':<10} {'CPU ms':<9} {'peak MiB':<9} {'self RMSE':<10} {'self max'}")
    for r in rows:
        print(f"{r['dataset']:<14} {r['coverage']:<5} {'on' if r['shading'] else 'off':<5} "
              f"{r['step']:<6g} {r['rmse']:<9.5f} {r['max']:<9.5f} {r['median_ms']:<10.1f} "
              f"{r['mapper_ms']:<10.1f} {r['cpu_ms']:<9.1f} {r['peak_mib']:<9.0f} "
              f"{r['self_rmse']:<10.5f} {r['self_max']:.5f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
