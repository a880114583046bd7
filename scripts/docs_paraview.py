"""Renders the README's ParaView picture from a `skewframe field` output folder.

    build/skewframe field data/plate.geo --size 0.3 -o out/plate
    xvfb-run -a pvbatch scripts/docs_paraview.py out/plate docs/images/paraview_plate.png

Needs Debian's paraview and xvfb packages (not installed by scripts/build). It opens
result.pvd (every data set of the run at once, checked), then shows field.vtu coloured by
the frame angle (cell data), frames.vtp as it is (the sign-free frames as segments, u
blue, v red: no Glyph filter), features.vtu and singularities.vtu, and saves the picture.
"""
import sys

from paraview.simple import (ColorBy, Glyph, GetActiveViewOrCreate, GetColorTransferFunction, GetScalarBar,
                             PVDReader, Render, SaveScreenshot, Show, XMLPolyDataReader,
                             XMLUnstructuredGridReader)

out = sys.argv[1]
png = sys.argv[2] if len(sys.argv) > 2 else "docs/images/paraview_plate.png"

collection = PVDReader(FileName=out + "/result.pvd")
collection.UpdatePipeline()
blocks = collection.GetDataInformation().DataInformation.GetNumberOfDataSets()
print("result.pvd: %d data sets" % blocks)
assert blocks == 4, blocks

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [1600, 900]
view.CameraParallelProjection = 1
view.OrientationAxesVisibility = 0
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass

field = XMLUnstructuredGridReader(FileName=[out + "/field.vtu"])
d = Show(field, view)
ColorBy(d, ("CELLS", "angle_deg"))
lut = GetColorTransferFunction("angle_deg")
lut.RGBPoints = [30.0, 0.45, 0.62, 0.9, 60.0, 0.75, 0.84, 0.97, 90.0, 1.0, 1.0, 1.0]  # skewed frames tinted
lut.AutomaticRescaleRangeMode = "Never"
d.SetScalarBarVisibility(view, True)
bar = GetScalarBar(lut, view)
bar.Title = "frame angle (deg)"
bar.ComponentTitle = ""
bar.TitleColor = bar.LabelColor = [0, 0, 0]
bar.TitleFontSize = bar.LabelFontSize = 20
bar.WindowLocation = "Any Location"
bar.Position = [0.88, 0.25]
bar.ScalarBarLength = 0.5
bar.AddRangeLabels = 0
d.Ambient, d.Diffuse = 1.0, 0.0  # the colour map's colours as they are, unshaded

frames = XMLPolyDataReader(FileName=[out + "/frames.vtp"])
f = Show(frames, view)
ColorBy(f, ("CELLS", "direction"))
dl = GetColorTransferFunction("direction")
dl.InterpretValuesAsCategories = 1
dl.Annotations = ["0", "u", "1", "v"]
dl.IndexedColors = [0.12, 0.35, 0.85, 0.85, 0.15, 0.1]
f.LineWidth = 1.5
f.Position = [0, 0, 0.01]  # above the surface
f.SetScalarBarVisibility(view, False)

features = XMLUnstructuredGridReader(FileName=[out + "/features.vtu"])
e = Show(features, view)
ColorBy(e, None)
e.AmbientColor = e.DiffuseColor = [0, 0, 0]
e.LineWidth = 2.5
e.Position = [0, 0, 0.02]

sings = XMLUnstructuredGridReader(FileName=[out + "/singularities.vtu"])
dots = Glyph(Input=sings, GlyphType="Sphere")
dots.ScaleArray = ["POINTS", "No scale array"]
dots.ScaleFactor = 0.25
dots.GlyphMode = "All Points"
s = Show(dots, view)
ColorBy(s, None)
s.AmbientColor = s.DiffuseColor = [0.95, 0.55, 0.0]
s.Position = [0, 0, 0.2]

view.InteractionMode = "2D"
view.ResetCamera()
Render(view)
bounds = field.GetDataInformation().GetBounds()
view.CameraFocalPoint = [0.5 * (bounds[0] + bounds[1]) + 0.1 * (bounds[1] - bounds[0]), 0.5 * (bounds[2] + bounds[3]), 0]
view.CameraPosition = [view.CameraFocalPoint[0], view.CameraFocalPoint[1], 10 * (bounds[1] - bounds[0])]
view.CameraViewUp = [0, 1, 0]
view.CameraParallelScale = 0.6 * (bounds[3] - bounds[2])
Render(view)
SaveScreenshot(png, view, ImageResolution=[1600, 900])
print("wrote", png)
