"""ParaView view of a ChuteLab run: grains as spheres coloured by sliding state.

    pvpython scripts/paraview_sliding.py RUN_DIR [--contacts] [--screenshot FILE.png]
    paraview --script=scripts/paraview_sliding.py      (asks nothing: set CHUTELAB_RUN=RUN_DIR)

Opens RUN_DIR/grains.pvd (and, with --contacts, RUN_DIR/contacts.pvd), draws each grain as a
sphere of its own radius and colours it by the categorical array `sliding_state` with the
same colours as `chutelab render --color sliding`:
  3 = at least one sliding contact, 2 = sticking contacts only, 1 = no contact, 0 = base grain.
The contact network, when shown, is coloured by `sliding` (1 = the Coulomb limit is reached).
The animation runs over the run's frames; the view starts at the last one.
"""
import argparse
import os
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetAnimationScene, GetColorTransferFunction,
                             GetScalarBar, PVDReader, Render, SaveScreenshot, Show)

# ChuteLab's categorical colours (render/style.hpp), 0..255 -> 0..1.
STATES = [
    (0, "base grain", (150, 150, 150)),
    (1, "no contact", (240, 228, 66)),
    (2, "sticking contacts only", (0, 114, 178)),
    (3, ">= 1 sliding contact", (213, 94, 0)),
]


def categorical(lut, entries):
    lut.InterpretValuesAsCategories = 1
    lut.AnnotationsInitialized = 1
    lut.Annotations = [x for value, name, _ in entries for x in (str(value), name)]
    lut.IndexedColors = [c / 255.0 for _, _, rgb in entries for c in rgb]


def legend(bar, title, position):
    """A legend a reader can use on the white background: black text, titled, at a fixed place
    beside the grains (normalised view coordinates of its lower left corner)."""
    bar.Title = title
    bar.ComponentTitle = ""
    bar.TitleColor = [0.0, 0.0, 0.0]
    bar.LabelColor = [0.0, 0.0, 0.0]
    bar.TitleFontSize = 20
    bar.LabelFontSize = 18
    bar.TitleBold = 1
    bar.HorizontalTitle = 1
    bar.TextPosition = "Ticks left/bottom, annotations right/top"  # the names right of the colours
    bar.WindowLocation = "Any Location"
    bar.Orientation = "Vertical"
    bar.Position = list(position)
    bar.ScalarBarLength = 0.24
    bar.ScalarBarThickness = 20
    try:
        bar.UseCustomLabels = 0
        bar.DrawTickLabels = 1
    except AttributeError:
        pass


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run_dir", nargs="?", default=os.environ.get("CHUTELAB_RUN", "."))
    p.add_argument("--contacts", action="store_true", help="also show the contact network")
    p.add_argument("--screenshot", help="save the last frame to this PNG and exit")
    p.add_argument("--size", default="1600x1200", help="screenshot size, WxH")
    a = p.parse_args(argv)
    grains_pvd = os.path.join(a.run_dir, "grains.pvd")
    if not os.path.exists(grains_pvd):
        sys.exit("no %s: run with output.vtk_interval > 0" % grains_pvd)

    view = GetActiveViewOrCreate("RenderView")
    view.Background = [1, 1, 1]
    try:
        view.UseColorPaletteForBackground = 0  # ParaView >= 5.10
    except AttributeError:
        pass
    view.OrientationAxesVisibility = 1
    try:
        view.OrientationAxesLabelColor = [0.0, 0.0, 0.0]
    except AttributeError:
        pass

    grains = PVDReader(registrationName="grains", FileName=grains_pvd)
    g = Show(grains, view)
    g.Representation = "Point Gaussian"
    g.ShaderPreset = "Sphere"
    g.GaussianRadius = 1.0  # times the radius array: true grain sizes
    g.ScaleByArray = 1
    g.SetScaleArray = ["POINTS", "radius"]
    try:
        g.UseScaleFunction = 0  # use radius as it is, not through a transfer function
    except AttributeError:
        pass
    ColorBy(g, ("POINTS", "sliding_state"))
    lut = GetColorTransferFunction("sliding_state")
    categorical(lut, STATES)
    g.SetScalarBarVisibility(view, True)
    legend(GetScalarBar(lut, view), "grain state", (0.07, 0.62))

    if a.contacts:
        contacts = PVDReader(registrationName="contacts", FileName=os.path.join(a.run_dir, "contacts.pvd"))
        c = Show(contacts, view)
        c.Representation = "Surface"
        c.LineWidth = 2.0
        ColorBy(c, ("CELLS", "sliding"))
        contact_lut = GetColorTransferFunction("sliding")
        categorical(contact_lut, [(0, "sticking", (0, 114, 178)), (1, "sliding", (213, 94, 0))])
        c.SetScalarBarVisibility(view, True)
        legend(GetScalarBar(contact_lut, view), "contact sliding", (0.07, 0.28))

    # From the front (-y), a little to the left and above, as chutelab render does.
    view.ResetCamera()
    cam = view.GetActiveCamera()
    fp = cam.GetFocalPoint()
    dist = cam.GetDistance()
    view.CameraPosition = [fp[0] - 0.35 * dist, fp[1] - 0.85 * dist, fp[2] + 0.4 * dist]
    view.CameraFocalPoint = list(fp)
    view.CameraViewUp = [0, 0, 1]
    view.ResetCamera()
    # The legends sit in the left quarter: the camera moves left (along its right vector, the
    # view direction x up) so the grains are drawn in the right three quarters, and steps back a
    # little to keep all of them in the picture.
    cam = view.GetActiveCamera()
    cam.Dolly(1.0)
    fp, pos = list(cam.GetFocalPoint()), list(cam.GetPosition())
    d = [f - p for f, p in zip(fp, pos)]
    right = [d[1], -d[0], 0.0]  # d x (0, 0, 1)
    norm = (right[0] ** 2 + right[1] ** 2) ** 0.5 or 1.0
    shift = -0.1 * cam.GetDistance() / norm
    view.CameraFocalPoint = [fp[0] + shift * right[0], fp[1] + shift * right[1], fp[2]]
    view.CameraPosition = [pos[0] + shift * right[0], pos[1] + shift * right[1], pos[2]]

    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    scene.AnimationTime = grains.TimestepValues[-1] if grains.TimestepValues else 0.0

    if a.screenshot:
        w, h = (int(x) for x in a.size.lower().split("x"))
        view.ViewSize = [w, h]  # fonts at the sizes set above, not scaled from a smaller view
        SaveScreenshot(a.screenshot, view, ImageResolution=[w, h])
    else:
        Render(view)


if __name__ == "__main__":
    main(sys.argv[1:])
