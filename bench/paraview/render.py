"""pvbatch script: bench-paraview's ParaView side (scripts/bench-paraview.py runs it).

Run as `mpirun -np N pvbatch render.py --mesh M.vtp --out DIR --repeat R ...` under xvfb-run.
Every rank reads the whole world-space mesh RasterFlow probed and keeps faces
[⌊T·r/N⌋, ⌊T·(r+1)/N⌋), RasterFlow's own split; IceT composites the ranks' images. Rank 0
times R still renders after 2 warm-up renders and writes DIR/paraview.json with the times,
ParaView's timer log lines and the picture DIR/paraview.png.
"""
import argparse
import json
import os
import statistics
import sys
import time

import paraview.simple
from paraview.simple import (AddLight, GetActiveViewOrCreate, ProgrammableSource, Render,
                             SaveScreenshot, Show)
import paraview.benchmark.logbase as logbase
from paraview import servermanager

parser = argparse.ArgumentParser()
parser.add_argument("--mesh", required=True, help="world-space mesh, .vtp (RasterFlow's probe)")
parser.add_argument("--out", required=True, help="folder for paraview.json and paraview.png")
parser.add_argument("--repeat", type=int, default=5)
parser.add_argument("--warmup", type=int, default=2)
parser.add_argument("--size", default="1920x1080")
parser.add_argument("--eye", default="0,0,3.2")
parser.add_argument("--target", default="0,0,0")
parser.add_argument("--up", default="0,1,0")
parser.add_argument("--fovy", type=float, default=40.0)
parser.add_argument("--kd", default="0.75,0.6,0.45")
parser.add_argument("--ks", type=float, default=0.4)
parser.add_argument("--shininess", type=float, default=32.0)
parser.add_argument("--ambient", type=float, default=0.045, help="ka · the ambient light, grey")
parser.add_argument("--light", default="3,4,5", help="point light position, world space")
parser.add_argument("--light-color", default="1,0.95,0.9")
parser.add_argument("--background", default="0.06,0.06,0.08")
args = parser.parse_args()


def vec(text):
    return [float(x) for x in text.split(",")]


# The source's script runs on every rank: read the whole file, keep this rank's faces.
# The pipeline asks rank r for piece r of N; CAN_HANDLE_PIECE_REQUEST says this source
# answers that itself (else VTK would run it on piece 0 only).
SPLIT = r"""
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
from vtkmodules.vtkFiltersCore import vtkExtractCells
from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp
info = self.GetOutputInformation(0)
piece = info.Get(sddp.UPDATE_PIECE_NUMBER())
pieces = info.Get(sddp.UPDATE_NUMBER_OF_PIECES())
reader = vtkXMLPolyDataReader()
reader.SetFileName(%r)
reader.Update()
whole = reader.GetOutput()
T = whole.GetNumberOfCells()
begin, end = T * piece // pieces, T * (piece + 1) // pieces
mine = vtkExtractCells()
mine.SetInputData(whole)
if end > begin:
    mine.AddCellRange(begin, end - 1)
surface = vtkGeometryFilter()
surface.SetInputConnection(mine.GetOutputPort())
surface.Update()
self.GetPolyDataOutput().ShallowCopy(surface.GetOutput())
"""
SPLIT_INFO = r"""
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm
self.GetOutputInformation(0).Set(vtkAlgorithm.CAN_HANDLE_PIECE_REQUEST(), 1)
"""

logbase.maximize_logs()
timer_log = servermanager.ProxyManager().NewProxy("misc", "TimerLog")
paraview.simple._DisableFirstRenderCameraReset()  # keep the graph's camera
source = ProgrammableSource()
source.OutputDataSetType = "vtkPolyData"
source.Script = SPLIT % os.path.abspath(args.mesh)
source.ScriptRequestInformation = SPLIT_INFO

view = GetActiveViewOrCreate("RenderView")
width, height = (int(x) for x in args.size.split("x"))
view.ViewSize = [width, height]
view.OrientationAxesVisibility = 0
view.Background = vec(args.background)
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.CameraPosition = vec(args.eye)
view.CameraFocalPoint = vec(args.target)
view.CameraViewUp = vec(args.up)
view.CameraViewAngle = args.fovy
# One point light at the graph's position instead of ParaView's light kit.
view.UseLight = 0
light = AddLight(view=view)
light.Coords = "Scene"
light.Position = vec(args.light)
light.FocalPoint = vec(args.target)
light.Type = "Positional"
light.ConeAngle = 90  # 90° or more: no spotlight cone
light.Intensity = 1.0
light.DiffuseColor = vec(args.light_color)

rep = Show(source, view)
rep.Representation = "Surface"
rep.Interpolation = "Gouraud"
rep.DiffuseColor = vec(args.kd)
rep.AmbientColor = [1.0, 1.0, 1.0]
rep.Ambient = args.ambient
rep.Diffuse = 1.0
rep.Specular = args.ks
rep.SpecularPower = args.shininess
rep.BackfaceRepresentation = "Cull Backface"
rep.ColorArrayName = [None, ""]

for _ in range(args.warmup):
    Render(view)
# The log from here on holds the timed renders only, on every rank.
timer_log.InvokeCommand("ResetLog")
frames = []
for _ in range(args.repeat):
    t0 = time.perf_counter()
    Render(view)
    frames.append(1e3 * (time.perf_counter() - t0))

logbase.get_logs()
lines = []
for log in logbase.logs:
    lines.append("# rank %d" % log.rank)
    lines.extend(l for l in log.lines if l.strip())
os.makedirs(args.out, exist_ok=True)
SaveScreenshot(os.path.join(args.out, "paraview.png"), view, ImageResolution=[width, height])
pm = servermanager.vtkProcessModule.GetProcessModule()
with open(os.path.join(args.out, "paraview.json"), "w") as f:
    json.dump({"ranks": pm.GetNumberOfLocalPartitions(), "frames_ms": frames,
               "camera": {"position": list(view.CameraPosition),
                          "focal_point": list(view.CameraFocalPoint),
                          "view_up": list(view.CameraViewUp), "view_angle": view.CameraViewAngle},
               "frame_ms": statistics.median(frames), "log": lines}, f, indent=1)
