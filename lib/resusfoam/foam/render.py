"""``resusfoam render``: deposit maps on the wall to PNG with pyvista, off-screen (EGL; no display needed).

One panel per write time, the deposit patch seen from the fluid side, coloured by a library surface field
(default ``resuspensionDepositedNumber``, particles per m2), restricted to the monolayer's box when it has one,
with one colour scale for all panels so that the panels compare.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError

__all__ = ["render_deposit"]


def _box(case: Path, patch: str):
    from . import case as fc

    for m in fc.models(case):
        if patch in m.patches and m.box is not None:
            return m.box
    return None


def render_deposit(case: str | Path, *, times: list[str] | None = None, field: str = "resuspensionDepositedNumber",
                   out: str | Path | None = None, patch: str | None = None,
                   window: tuple[int, int] = (1200, 260)) -> Path:
    """Render ``field`` on the deposit patch at ``times`` into one PNG; returns its path."""
    from . import case as fc
    from .fields import SURFACE_FIELDS, _pyvista, default_patch, field_times, patch_at, reader, select_times

    from ..inputs import plot_output

    case = fc.check_case(case)
    plot_output("--out", out or case / "deposit.png")
    if field not in SURFACE_FIELDS:
        raise InputError("--field", f"must be one of {', '.join(SURFACE_FIELDS)}, got {field!r}")
    patch = patch or default_patch(case)
    pv = _pyvista()
    r = reader(case, patch)
    sel = select_times(field_times(r, field, case), times)
    meshes = []
    for t in sel:
        m = patch_at(r, patch, t)
        if field not in m.cell_data:
            raise InputError("--time", f"no field {field} on {patch} at t = {t:g}")
        box = _box(case, patch)
        if box is not None:
            c = m.cell_centers().points
            lo, hi = np.array(box[0]), np.array(box[1])
            keep = np.nonzero(np.all((c >= lo - 1e-12) & (c <= hi + 1e-12), axis=1))[0]
            if keep.size:
                m = m.extract_cells(keep)
        meshes.append((t, m))
    vmax = max(float(np.max(m.cell_data[field])) for _, m in meshes) or 1.0
    out = Path(out) if out else case / "deposit.png"
    out.parent.mkdir(parents=True, exist_ok=True)
    n = len(meshes)
    pl = pv.Plotter(off_screen=True, shape=(n, 1), window_size=(window[0], window[1] * n), border=False)
    try:
        for i, (t, m) in enumerate(meshes):
            pl.subplot(i, 0)
            pl.add_mesh(m, scalars=field, clim=(0.0, vmax), cmap="viridis", show_edges=False,
                        scalar_bar_args={"title": f"{field} (t = {t:g} s)", "vertical": False,
                                         "position_x": 0.25, "position_y": 0.02, "width": 0.5, "height": 0.18,
                                         "title_font_size": 14, "label_font_size": 12}
                        if i == n - 1 else None, show_scalar_bar=(i == n - 1))
            pl.add_text(f"t = {t:g} s   ({patch}, seen from the fluid)", font_size=10, position="upper_left")
            pl.view_xz()
            pl.reset_camera(bounds=m.bounds)
            pl.camera.zoom(2.2)
        tmp = out.with_name(out.stem + ".tmp.png")
        pl.screenshot(str(tmp))
        tmp.replace(out)
    finally:
        pl.close()
    return out
