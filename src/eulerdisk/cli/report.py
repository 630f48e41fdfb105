"""Subcommands ``reproduce``, ``sound`` and ``animate``.

Thin, like the rest of the CLI: argument parsing here, the work in ``eulerdisk.analysis.report``,
``.sound`` and ``.animate``. Bad input raises :class:`~eulerdisk.ConfigError` (one line on
stderr, exit status 2).
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

from eulerdisk.cli.common import EXIT_OK, load_result, writing
from eulerdisk.config import ConfigError


def run_reproduce(args) -> int:
    from eulerdisk.analysis.report import check_out_dir, reproduce

    out = Path(args.out)
    check_out_dir(out, args.force)
    if args.force and out.is_dir():
        for sub in ("figures", "runs"):
            if (out / sub).is_dir():
                shutil.rmtree(out / sub)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ConfigError("--out", f"cannot create {str(out)!r}: {e.strerror or e}") from None
    log = (lambda s: None) if args.quiet else (lambda s: print(s, flush=True))
    with writing(out, note="what was written before is complete (atomic writes)"):
        data = reproduce(out, quick=args.quick, log=log)
    if not args.quiet:
        for c in data["claims"]:
            print(f"  claim {c['number']}: {c['verdict']:15s} {c['title']}")
        print(f"reproduce took {data['wall_s']:.1f} s")
    return EXIT_OK


def _float(name: str):
    def conv(s: str) -> float:
        try:
            v = float(s)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name}: {s!r} is not a number") from None
        return v
    return conv


def _pitch(s: str):
    """``--pitch``: ``auto``, ``tape`` or a number (its range is checked by make_sound: one line)."""
    if s.strip().lower() in ("auto", "tape"):
        return s.strip().lower()
    try:
        return float(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--pitch: {s!r} is not a number, auto or tape") from None


def run_sound(args) -> int:
    from eulerdisk.analysis import sound as snd

    result, path = load_result(args.result)
    if args.signal is None:  # the bending: w1, or with the free plate's modes the rim's deflection at P
        args.signal = "w1" if "w1" in result.columns else "rim_deflection"
    out = Path(args.out) if args.out else path.with_name(f"sound_{args.signal}.wav")
    if out.suffix.lower() != ".wav":
        raise ConfigError("--out", f"{str(out)!r} must end in .wav")
    s = snd.make_sound(result, args.signal, speed=args.speed, pitch=args.pitch, level=args.level,
                        t_start=args.start, t_end=args.end)
    png = out.with_name(out.stem + "_spectrogram.png")
    with writing(out):
        snd.write_wav(s, out)
    with writing(png, note=f"{out} is complete"):
        snd.spectrogram_png(s, png)
    print(s.describe())
    print(f"wrote {out} ({s.duration_s:.3g} s) and {png}")
    return EXIT_OK


def run_animate(args) -> int:
    from eulerdisk.analysis import animate as an

    result, path = load_result(args.result)
    out = Path(args.out) if args.out else path.with_name("disk.gif")
    if args.exaggerate is not None and not args.exaggerate > 0:
        raise ConfigError("--exaggerate", f"{args.exaggerate!r} is out of range; allowed: > 0")

    def progress(i, n):
        if not args.quiet and (i == n or i % 25 == 0):
            print(f"\r  frame {i}/{n}", end="" if i < n else "\n", file=sys.stderr, flush=True)

    with writing(out):
        info = an.animate(result, out, exaggerate=args.exaggerate, fps=args.fps, speed=args.speed,
                          t_start=args.start, t_end=args.end, progress=progress)
    print(info.describe())
    print(f"wrote {out}")
    return EXIT_OK


def register(sub) -> None:
    """Add ``reproduce``, ``sound`` and ``animate`` to the ``eulerdisk`` parser."""
    r = sub.add_parser("reproduce", help="run the paper's cases, redraw Figs 3-11, test its claims; write a report")
    r.add_argument("--out", metavar="DIR", default="out/reproduce", help="output folder (default out/reproduce)")
    r.add_argument("--force", action="store_true", help="overwrite an existing output folder")
    r.add_argument("--quick", action="store_true", help="shortened runs (a preview: the verdicts then mean little)")
    r.add_argument("--quiet", action="store_true", help="no progress lines")
    r.set_defaults(func=run_reproduce)

    s = sub.add_parser("sound", help="a run as a 16-bit 44.1 kHz WAV (time and pitch scaled) and its spectrogram",
                       description="Play a run as sound. Time and pitch are scaled independently: the sound lasts "
                                   "the simulated span / SPEED and every simulated frequency is heard x PITCH. "
                                   "Defaults: speed 2, pitch auto (the loudest simulated tone near 700 Hz): the "
                                   "paper's 16 s pseudosteady run gives 8 s of sound, its 1.9-9 Hz forcing heard "
                                   "at 0.5-2.4 kHz (pitch 270). When pitch and speed differ, librosa's phase "
                                   "vocoder stretches the time, keeping the frequencies. What was done is printed.")
    s.add_argument("result", metavar="RESULT.nc", help="a result.nc (or the folder holding it)")
    s.add_argument("--signal", choices=("w1", "normal_force", "rim_deflection"), default=None,
                   help="what to play (default: w1, or rim_deflection for a model.basis = free-plate result)")
    s.add_argument("--out", metavar="FILE.wav", help="output (default sound_<signal>.wav beside RESULT.nc)")
    s.add_argument("--speed", type=_float("--speed"), default=2.0,
                   help="time compression (> 0): the sound lasts the simulated span / SPEED; frequencies are not "
                        "changed by it (default 2)")
    s.add_argument("--pitch", type=_pitch, default="auto", metavar="PITCH|auto|tape",
                   help="every simulated frequency is heard x PITCH (> 0), whatever the speed; auto: the loudest "
                        "simulated tone near 700 Hz, or 1 if it is already in 200 Hz-4 kHz; tape: = SPEED (played "
                        "faster like a tape) (default auto)")
    s.add_argument("--level", type=_float("--level"), default=0.5,
                   help="loudness levelling exponent in [0, 1]; 0 keeps the physical amplitudes (default 0.5)")
    s.add_argument("--start", type=_float("--start"), help="simulated start time [s]")
    s.add_argument("--end", type=_float("--end"), help="simulated end time [s]")
    s.set_defaults(func=run_sound)

    a = sub.add_parser("animate", help="a 3-D animation of a run (GIF, or MP4 by the ffmpeg imageio-ffmpeg ships)")
    a.add_argument("result", metavar="RESULT.nc", help="a result.nc (or the folder holding it)")
    a.add_argument("--out", metavar="disk.gif|disk.mp4", help="output (default disk.gif beside RESULT.nc)")
    a.add_argument("--exaggerate", type=_float("--exaggerate"), metavar="N",
                   help="multiply the bending w1 by N (default: so that the largest |w1| is 12 %% of R)")
    a.add_argument("--fps", type=_float("--fps"), default=15.0, help="frames per second (default 15)")
    a.add_argument("--speed", type=_float("--speed"), default=1.0,
                   help="simulated seconds per second of animation (default 1: real time)")
    a.add_argument("--start", type=_float("--start"), help="simulated start time [s]")
    a.add_argument("--end", type=_float("--end"), help="simulated end time [s]")
    a.add_argument("--quiet", action="store_true", help="no progress")
    a.set_defaults(func=run_animate)
