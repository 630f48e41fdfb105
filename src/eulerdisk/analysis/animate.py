"""See the disk: a 3-D animation of a run (matplotlib, Agg backend: works headless).

The disk is drawn from its placement (paper eq. 3), ``x = r1 + A (X, Y, w1 f(X, Y))`` with the
bending amplitude multiplied by a stated factor (``exaggerate``) so that the paraboloid sag and
its vibration are visible (the real ``|w1|`` is ~1e-4 m on a 0.5 m disk). The table is the plane
``z = 0``; the contact point P is drawn in red with the path it has traced, a radius painted on
the disk shows the spin, and the simulated time, inclination and exaggeration are printed.

GIF is written with Pillow (always available with matplotlib); MP4 (H.264, yuv420p) with the ffmpeg
executable that the ``imageio-ffmpeg`` wheel ships (no system ffmpeg needed; ``IMAGEIO_FFMPEG_EXE``
chooses another), each frame piped to it as raw RGB. Both are written to a temporary file beside the
target and renamed over it when complete.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eulerdisk.config import ConfigError

FORMATS = (".gif", ".mp4")


@dataclass(frozen=True)
class AnimationInfo:
    """What was written.

    Attributes
    ----------
    path : Path
    frames : int
    fps : float
    speed : float
        Simulated seconds per second of animation.
    exaggerate : float
        Factor applied to ``w1``.
    t0, t1 : float
        Simulated span [s].
    """

    path: Path
    frames: int
    fps: float
    speed: float
    exaggerate: float
    t0: float
    t1: float

    def describe(self) -> str:
        return (f"{self.frames} frames at {self.fps:g} fps: t = {self.t0:.4g}-{self.t1:.4g} s simulated at "
                f"{self.speed:g}x real time ({(self.t1 - self.t0) / self.speed:.3g} s of animation); "
                f"bending exaggerated {self.exaggerate:g}x")


def _nodal_lines(ax, rr, aa, w, ex, A, r1) -> list:
    """The zero level of the deflection ``w`` (grid ``aa x rr``) drawn on the deformed disk."""
    import contourpy

    arts = []
    gen = contourpy.contour_generator(rr, aa, w)
    for line in gen.lines(0.0):
        if len(line) < 2:
            continue
        r = line[:, 0]
        a = line[:, 1]
        X, Y = r * np.sin(a), -r * np.cos(a)
        body = np.stack([X, Y, np.zeros_like(r)], axis=-1)  # on the zero level the deflection is 0
        world = body @ A.T + r1
        arts += ax.plot(world[:, 0], world[:, 1], world[:, 2], color="k", lw=0.9, zorder=3)
    return arts


def auto_exaggeration(result, fraction: float = 0.12) -> float:
    """A round factor that makes the largest ``|w1|`` of the run (with the free plate's modes: the
    largest rim deflection at the contact point) ``fraction`` of the radius (one significant digit; 1
    if the disk does not bend)."""
    ds = result.dataset
    w = np.asarray(ds["w1"].values if "w1" in ds else ds["rim_deflection"].values, dtype=float)
    w = w[np.isfinite(w)]
    peak = float(np.max(np.abs(w))) if w.size else 0.0
    if peak <= 0:
        return 1.0
    x = fraction * result.config.disk.radius / peak
    e = 10 ** math.floor(math.log10(x))
    return float(max(1.0, round(x / e) * e))


def ffmpeg_exe() -> str | None:
    """The ffmpeg that encodes MP4: imageio-ffmpeg's own binary (or ``IMAGEIO_FFMPEG_EXE``); None if
    there is none."""
    try:
        import imageio_ffmpeg

        return imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError):
        return None


def mp4_available() -> bool:
    """True if an ffmpeg to encode MP4 is found (see :func:`ffmpeg_exe`)."""
    return ffmpeg_exe() is not None


def _rotation(phi: np.ndarray, theta: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """``A = Rz(phi) Rx(theta) Rz(psi)`` for arrays of angles, shape ``(n, 3, 3)``."""
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp_ = np.cos(psi), np.sin(psi)
    A = np.empty(phi.shape + (3, 3))
    A[..., 0, 0] = cf * cp - sf * ct * sp_
    A[..., 0, 1] = -cf * sp_ - sf * ct * cp
    A[..., 0, 2] = sf * st
    A[..., 1, 0] = sf * cp + cf * ct * sp_
    A[..., 1, 1] = -sf * sp_ + cf * ct * cp
    A[..., 1, 2] = -cf * st
    A[..., 2, 0] = st * sp_
    A[..., 2, 1] = st * cp
    A[..., 2, 2] = ct
    return A


def _write_gif(fig, draw, n: int, fps: float, path: str) -> None:
    """Render ``n`` frames and write them as one GIF with a single palette (taken from the first
    frame plus the pure colours of the markers), so that colours do not flicker between frames and
    the red contact point stays red."""
    from PIL import Image

    def grab(i: int) -> Image.Image:
        draw(i)
        fig.canvas.draw()
        return Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3].copy())

    first = grab(0)
    swatch = Image.new("RGB", (first.width, 8))
    for k, col in enumerate([(255, 0, 0), (139, 0, 0), (0, 0, 0), (255, 255, 255)]):
        swatch.paste(col, (k * first.width // 4, 0, (k + 1) * first.width // 4, 8))
    sample = Image.new("RGB", (first.width, first.height + 8))
    sample.paste(first, (0, 0))
    sample.paste(swatch, (0, first.height))
    pal = sample.quantize(colors=255, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    frames = [first.quantize(palette=pal, dither=Image.Dither.NONE)]
    for i in range(1, n):
        frames.append(grab(i).quantize(palette=pal, dither=Image.Dither.NONE))
    frames[0].save(path, format="GIF", save_all=True, append_images=frames[1:], duration=max(20, round(1000 / fps)),
                   loop=0, optimize=False)


def _write_mp4(fig, draw, n: int, fps: float, path: str) -> None:
    """Render ``n`` frames and pipe them to ffmpeg (imageio-ffmpeg) as H.264 in yuv420p; frames are
    padded with white to a multiple of 16 pixels (what the encoder wants) rather than rescaled."""
    import imageio_ffmpeg

    def grab(i: int) -> np.ndarray:
        draw(i)
        fig.canvas.draw()
        return np.asarray(fig.canvas.buffer_rgba())[..., :3]

    first = grab(0)
    h, w = first.shape[:2]
    H, W = -(-h // 16) * 16, -(-w // 16) * 16
    frame = np.full((H, W, 3), 255, dtype=np.uint8)
    writer = imageio_ffmpeg.write_frames(path, (W, H), fps=fps, codec="libx264", pix_fmt_in="rgb24",
                                         pix_fmt_out="yuv420p", macro_block_size=16, quality=None,
                                         output_params=["-crf", "20", "-movflags", "+faststart"])
    writer.send(None)  # start ffmpeg
    try:
        for i in range(n):
            frame[:h, :w] = first if i == 0 else grab(i)
            writer.send(np.ascontiguousarray(frame))
    finally:
        writer.close()


def animate(result, out: str | Path, *, exaggerate: float | None = None, fps: float = 15.0, speed: float = 1.0,
            t_start: float | None = None, t_end: float | None = None, max_frames: int = 900, dpi: int = 80,
            size: tuple[float, float] = (5.6, 4.4), progress=None) -> AnimationInfo:
    """Render the run as an animated GIF or MP4.

    Parameters
    ----------
    result : Result
    out : path
        ``*.gif`` (Pillow) or ``*.mp4`` (H.264, imageio-ffmpeg's ffmpeg).
    exaggerate : float, optional
        Factor on ``w1`` (default :func:`auto_exaggeration`).
    fps : float
        Frames per second of the animation.
    speed : float
        Simulated seconds per second of animation (1 = real time).
    t_start, t_end : float, optional
        Simulated span (default: the whole run).
    max_frames : int
        Refuse (ConfigError) to render more frames than this.
    dpi, size
        Resolution and figure size in inches.
    progress : callable, optional
        Called as ``progress(i, n)`` after each frame.

    Returns
    -------
    AnimationInfo
    """
    out = Path(out)
    ext = out.suffix.lower()
    if ext not in FORMATS:
        raise ConfigError("--out", f"{str(out)!r} has an unknown extension; allowed: .gif, .mp4")
    if ext == ".mp4" and not mp4_available():
        raise ConfigError("--out", "writing .mp4 needs the ffmpeg that the imageio-ffmpeg package ships, and none "
                                   "was found; reinstall eulerdisk's dependencies (or set IMAGEIO_FFMPEG_EXE) or "
                                   "write a .gif")
    if not (fps > 0 and speed > 0):
        raise ConfigError("--fps/--speed", "both must be > 0")
    ex = auto_exaggeration(result) if exaggerate is None else float(exaggerate)
    if not (ex > 0 and math.isfinite(ex)):
        raise ConfigError("--exaggerate", f"{exaggerate!r} is out of range; allowed: > 0")

    ds = result.dataset
    t = np.asarray(ds["t"].values, dtype=float)
    if t.size < 2:
        raise ConfigError("RESULT", "the run has fewer than two samples")
    a = t[0] if t_start is None else max(t[0], float(t_start))
    b = t[-1] if t_end is None else min(t[-1], float(t_end))
    if not b > a:
        raise ConfigError("--start/--end", f"empty span {a:g}-{b:g} s; the run covers {t[0]:g}-{t[-1]:g} s")
    n = int(math.floor((b - a) * fps / speed + 1e-9)) + 1
    if n > max_frames:
        raise ConfigError("--fps/--speed", f"{n} frames would be rendered (limit {max_frames}); lower --fps, raise "
                                           f"--speed or shorten the span with --start/--end")
    tf = a + np.arange(n) * speed / fps

    def at(name: str) -> np.ndarray:
        return np.interp(tf, t, np.asarray(ds[name].values, dtype=float))

    # angles interpolated unwrapped (they are continuous in the state)
    x1, y1, z1 = at("x1"), at("y1"), at("z1")
    phi, theta, psi = at("phi"), at("theta"), at("psi")
    px, py = ds["contact_x"].values, ds["contact_y"].values
    A = _rotation(phi, theta, psi)
    R = result.config.disk.radius
    modal = "w1" not in ds

    nr, na = (13, 97) if modal else (7, 48)
    rr = np.linspace(0.0, R, nr)
    aa = np.linspace(0.0, 2 * np.pi, na)
    RR, AA = np.meshgrid(rr, aa)
    X, Y = RR * np.sin(AA), -RR * np.cos(AA)  # rim parameter gamma as in docs/model.md sec. 4
    fshape = 1.0 - (X**2 + Y**2) / R**2
    if modal:  # the deflection field sum_k q_k phi_k on the grid, per frame
        from eulerdisk.basis import build_basis
        from eulerdisk.plate import mode_shape

        basis = build_basis(result.config)
        body_angle = AA - 0.5 * np.pi  # (X, Y) = r (cos, sin) of the body angle
        shapes = [mode_shape(mode, RR / R) * (np.cos(mode.n * body_angle) if name.endswith("_cos")
                                              else np.sin(mode.n * body_angle))
                  for mode, name in zip(basis.modes, basis.names)]
        q = np.stack([at(name) for name in basis.names], axis=1)
        field = np.einsum("fk,kij->fij", q, np.array(shapes))
        w_scale = float(np.max(np.abs(field))) or 1.0
    else:
        w1 = at("w1")

    # view box: the whole span's centre positions +- R
    m = (t >= a) & (t <= b)
    xs, ys = ds["x1"].values[m], ds["y1"].values[m]  # the disk and P stay within R of the centre
    lo = np.array([xs.min() - 1.08 * R, ys.min() - 1.08 * R])
    hi = np.array([xs.max() + 1.08 * R, ys.max() + 1.08 * R])
    span = float(max(hi - lo))
    mid = 0.5 * (lo + hi)
    lo, hi = mid - span / 2, mid + span / 2
    th_max = float(np.max(ds["theta"].values[m]))
    ztop = max(0.3 * span, 1.05 * float(np.max(ds["z1"].values[m])) + R * math.sin(th_max))

    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=size, dpi=dpi)
    ax = fig.add_subplot(projection="3d")
    ax.computed_zorder = False  # draw in the order below: table, path, disk, rim, spoke, contact point
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(0, ztop)
    ax.set_box_aspect((1, 1, ztop / span), zoom=1.25)
    ax.view_init(elev=16, azim=-62)
    fig.subplots_adjust(left=0.0, right=0.97, bottom=0.02, top=0.98)
    ax.set_xlabel("x (m)", fontsize=8)
    ax.set_ylabel("y (m)", fontsize=8)
    ax.set_zlabel("z (m)", fontsize=8)
    ax.tick_params(labelsize=7)
    gx, gy = np.meshgrid(np.linspace(lo[0], hi[0], 2), np.linspace(lo[1], hi[1], 2))
    ax.plot_surface(gx, gy, np.zeros_like(gx), color="0.85", alpha=0.5, shade=False, zorder=0)
    title = fig.text(0.02, 0.95, "", fontsize=9, family="monospace")
    what = ("the free plate's modes, deflection x {ex:g} (exaggerated; red/blue: up/down, black: nodal lines)"
            if modal else "bending w1 x {ex:g} (exaggerated)").format(ex=ex)
    fig.text(0.02, 0.02, f"{what}; red: contact point P and its path", fontsize=7, color="0.3")
    path_line, = ax.plot([], [], [], color="tab:red", lw=0.9, alpha=0.7, zorder=1)
    p_dot, = ax.plot([], [], [], "o", color="red", mec="darkred", ms=5, zorder=5)
    spoke, = ax.plot([], [], [], color="k", lw=1.2, zorder=4)
    state = {"surf": None, "extra": []}
    cmap = plt.get_cmap("coolwarm")

    def draw(i: int):
        if state["surf"] is not None:
            state["surf"].remove()
        if modal:
            w = field[i]
            Z = ex * w
            shade = 0.5 + 0.5 * w / w_scale
        else:
            Z = ex * w1[i] * fshape
            shade = 0.5 + 0.5 * (fshape - 0.5) * (1.0 if w1[i] >= 0 else -1.0)
        body = np.stack([X, Y, Z], axis=-1)
        world = body @ A[i].T + np.array([x1[i], y1[i], z1[i]])
        for art in state["extra"]:
            art.remove()
        state["surf"] = ax.plot_surface(world[..., 0], world[..., 1], world[..., 2], facecolors=cmap(shade),
                                        linewidth=0, antialiased=False, shade=True, alpha=0.95, zorder=2)
        state["extra"] = ax.plot(world[:, -1, 0], world[:, -1, 1], world[:, -1, 2], color="0.15", lw=1.0, zorder=3)
        if modal:
            state["extra"] += _nodal_lines(ax, rr, aa, field[i], ex, A[i], np.array([x1[i], y1[i], z1[i]]))
        k = np.searchsorted(t, tf[i], side="right")
        j0 = np.searchsorted(t, a)
        path_line.set_data_3d(px[j0:k], py[j0:k], np.zeros(max(0, k - j0)))
        cx, cy = np.interp(tf[i], t, px), np.interp(tf[i], t, py)
        p_dot.set_data_3d([cx], [cy], [0.0])
        rim = np.array([0.0, -R, 0.0]) @ A[i].T + np.array([x1[i], y1[i], z1[i]])
        spoke.set_data_3d([x1[i], rim[0]], [y1[i], rim[1]], [z1[i], rim[2]])
        title.set_text(f"t = {tf[i]:6.3f} s   theta = {math.degrees(theta[i]):6.3f} deg")
        if progress is not None:
            progress(i + 1, n)
        return ()

    from eulerdisk._atomic import atomic_path

    try:
        with atomic_path(out, suffix=ext) as tmp:
            if ext == ".gif":
                _write_gif(fig, draw, n, fps, tmp)
            else:
                _write_mp4(fig, draw, n, fps, tmp)
    finally:
        plt.close(fig)
    return AnimationInfo(path=out, frames=n, fps=float(fps), speed=float(speed), exaggerate=ex, t0=float(a),
                         t1=float(tf[-1]))
